// One command of `scenekb` (check, eval, replay, ...): its name and summary, the arguments it
// declares on its CLI11 subcommand, and how it runs. cli.cpp keeps the table of commands; a
// new command is a file pair and one line there.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <memory>
#include <string>

#include "cli.h"

namespace scenekb::cli {

/// Where a command reads and writes.
struct Io {
  std::istream& in;  // what `-` names
  std::ostream& out;
  std::ostream& err;
  const WatchControl* watch = nullptr;
};

/// An argument wrong in substance (an atom that does not parse, an option that names what
/// the rules do not know), found after CLI11 accepted the command line: reported on `err`
/// already; the exit status is 2.
struct UsageError {};

class Command {
 public:
  virtual ~Command() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::string summary() const = 0;
  /// Declares the command's arguments and options on `app`, its subcommand, bound to the
  /// command's own members.
  virtual void declare(CLI::App& app) = 0;
  /// Runs the command as parsed: the exit status (0 done, 1 a problem with the inputs or the
  /// output, 2 a wrong command line). May throw UsageError.
  virtual int run(Io& io) = 0;
};

/// False if `out` can no longer be written (a full disk, a closed pipe): reported on `err`.
bool written(std::ostream& out, std::ostream& err);

}  // namespace scenekb::cli
