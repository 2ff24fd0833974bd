// scenekb COMMAND ...: the table of commands, the command line parsed with CLI11 (typed
// options, generated help, a usage error for anything it does not know), and one policy for
// what goes wrong: exit status 0 done; 1 a problem with the files or the output (or explain
// of an atom that does not hold); 2 a wrong command line; 3 an internal error (a bug).
#include "cli.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <memory>
#include <new>
#include <ostream>
#include <string>

#include "builtins_command.h"
#include "check_command.h"
#include "command.h"
#include "eval_command.h"
#include "experiment_command.h"
#include "explain_command.h"
#include "graph_command.h"
#include "perceive_command.h"
#include "replay_command.h"
#include "run_command.h"
#include "scenekb/engine/errors.h"
#include "scenekb/rules/diagnostics.h"
#include "state_command.h"

namespace scenekb::cli {

namespace {

// Every command, in the order `scenekb --help` lists them.
std::vector<std::unique_ptr<Command>> all_commands() {
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(check_command());
  commands.push_back(eval_command());
  commands.push_back(explain_command());
  commands.push_back(why_not_command());
  commands.push_back(graph_command());
  commands.push_back(builtins_command());
  commands.push_back(replay_command());
  commands.push_back(state_command());
  commands.push_back(whatif_command());
  commands.push_back(perceive_command());
  commands.push_back(run_command());
  commands.push_back(experiment_command());
  return commands;
}

}  // namespace

bool written(std::ostream& out, std::ostream& err) {
  out.flush();
  if (out) return true;
  const int error = errno;
  err << "scenekb: error: cannot write the output"
      << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << "\n";
  return false;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        const WatchControl* watch, std::istream* in) {
  const std::vector<std::unique_ptr<Command>> commands = all_commands();
  CLI::App app{
      "scenekb: check, evaluate and explain the rule files of a tabletop world model, "
      "replay observations through it, perceive frames",
      "scenekb"};
  app.require_subcommand(1, 1);
  app.fallthrough(false);
  std::vector<std::pair<CLI::App*, Command*>> subcommands;
  std::vector<std::string> names;
  for (const std::unique_ptr<Command>& c : commands) {
    CLI::App* sub = app.add_subcommand(c->name(), c->summary());
    c->declare(*sub);
    subcommands.emplace_back(sub, c.get());
    names.push_back(c->name());
  }
  CLI::App* help = app.add_subcommand("help", "this text");
  names.emplace_back("help");
  app.footer(
      "--rules may be given several times: later files override parameters of earlier ones.\n"
      "FACTS is YAML (facts: [...], events: [...]) or JSON lines ({\"pred\": ..., \"args\": "
      "[...]}).\n'scenekb COMMAND --help' describes one command. Exit status: 0 done, 1 "
      "problems in the files, 2 a wrong command line, 3 an internal error (a bug).");

  if (!args.empty() && !args[0].starts_with("-") &&
      std::find(names.begin(), names.end(), args[0]) == names.end()) {
    err << "scenekb: error: unknown command '" << rules::brief(args[0]) << "'"
        << rules::suggestion(args[0], names) << "\n"
        << "Run 'scenekb --help' for the commands.\n";
    return 2;
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    // `scenekb eval --help` describes eval; `scenekb --help` everything.
    const CLI::App* asked = &app;
    for (const CLI::App* sub : app.get_subcommands()) asked = sub;
    out << asked->help();
    return written(out, err) ? 0 : 1;
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    if (args.empty()) message = "no command given";
    // CLI11 says "--facts: At Most 1 required but received 2".
    if (auto at = message.find(": At Most 1 required but received"); at != std::string::npos) {
      message = message.substr(0, at) + " is given more than once; give it once";
    }
    err << "scenekb: error: " << message << "\n"
        << "Run 'scenekb --help' for the commands, 'scenekb COMMAND --help' for one.\n";
    return 2;
  }
  Io io{in != nullptr ? *in : std::cin, out, err, watch};
  try {
    if (app.got_subcommand(help)) {
      out << app.help();
      return written(out, err) ? 0 : 1;
    }
    for (const auto& [sub, command] : subcommands) {
      if (!app.got_subcommand(sub)) continue;
      const int status = command->run(io);
      return written(out, err) ? status : 1;
    }
    return 2;  // CLI11 required one subcommand: not reached
  } catch (const UsageError&) {
    return 2;
  } catch (const engine::InternalError& e) {
    // A bug, not bad input: said so, and with a status of its own.
    err << "scenekb: " << e.what() << "\n";
    return 3;
  } catch (const rules::InputError& e) {  // a file with errors: its located diagnostics
    err << e.what();
    return 1;
  } catch (const engine::EngineError& e) {
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    err << "scenekb: error: out of memory (see --max-facts and --max-justifications)\n";
    return 1;
  } catch (const std::exception& e) {  // a file system error while watching, say
    err << "scenekb: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace scenekb::cli
