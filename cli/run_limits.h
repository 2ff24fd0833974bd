// The limits every command that reads files or runs rules takes, as options: how large an
// input may be, how many facts and justifications the engine may hold, how deep `explain`
// goes. One declaration, so that every command spells and checks them alike.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <iosfwd>
#include <string>

#include "scenekb/engine/engine.h"

namespace scenekb::cli {

struct Limits {
  std::size_t max_input_bytes = std::size_t{1} << 30;
  std::size_t max_facts = engine::EngineOptions{}.max_facts;
  std::size_t max_justifications = engine::EngineOptions{}.max_justifications;
  std::size_t explain_depth = engine::EngineOptions{}.explain_depth;
  std::size_t explain_width = engine::EngineOptions{}.explain_width;
  std::size_t explain_lines = engine::EngineOptions{}.explain_lines;

  /// --max-input-bytes: "refuse `what` larger than this".
  void declare_input(CLI::App& app, const std::string& what);
  /// --max-facts and --max-justifications.
  void declare_engine(CLI::App& app);
  /// --explain-depth and --explain-width (explain's --depth and --width are the same limits
  /// under their own names).
  void declare_explain_depth(CLI::App& app, const std::string& flag = "--explain-depth");

  [[nodiscard]] engine::EngineOptions engine_options() const;
  /// Reports a limit out of range (engine::EngineOptions::validate(), an input limit of 0)
  /// under its flag. @throws UsageError.
  void require_valid(std::ostream& err) const;

 private:
  std::string explain_flag_ = "--explain-depth";
  std::string explain_width_flag_ = "--explain-width";
  std::string explain_lines_flag_ = "--explain-lines";
};

}  // namespace scenekb::cli
