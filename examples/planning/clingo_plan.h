// Planning with clingo (Debian's `gringo` package) over the KB's ASP export: runs
// `clingo blocksworld.lp FACTS` and reads the optimal plan back as the world model's actions.
// For the examples and tests: a program that embeds scenekb would link libclingo instead.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "scenekb/kb/actions.h"

namespace scenekb::planning {

/// One step of a plan: an action without its time (the executor gives it one).
struct Step {
  std::variant<kb::Pick, kb::PlaceOn, kb::PlaceOnTable> what;
};

struct Plan {
  bool found = false;  // clingo proved an optimum
  std::vector<Step> steps;
  std::string output;  // clingo's, whole
};

/// The goal "a tower of these colours, top first, on the table": goal_on(c1, c2). ...
inline std::string tower_goal(const std::vector<std::string>& top_first) {
  std::string goal;
  for (std::size_t i = 0; i + 1 < top_first.size(); ++i) {
    goal += "goal_on(" + top_first[i] + ", " + top_first[i + 1] + ").\n";
  }
  if (!top_first.empty()) goal += "goal_on_table(" + top_first.back() + ").\n";
  return goal;
}

/// Runs clingo on `encoding` (blocksworld.lp) with `facts` (kb::to_asp) and `goal`, the
/// horizon `n`, and reads the optimal answer's act(T, A) atoms in T order. `scratch` is a
/// file it may write the facts to. @throws std::runtime_error if clingo cannot be run.
inline Plan plan_with_clingo(const std::string& encoding, const std::string& facts,
                             const std::string& goal, const std::string& scratch, int n = 10) {
  std::ofstream(scratch) << facts << goal;
  const std::string command =
      "clingo --outf=0 -c n=" + std::to_string(n) + " '" + encoding + "' '" + scratch + "' 2>&1";
  // A shell runs it: the paths are the caller's own files, quoted (not for untrusted input).
  FILE* pipe = popen(command.c_str(), "r");  // NOLINT(bugprone-command-processor)
  if (pipe == nullptr) throw std::runtime_error("cannot run clingo");
  Plan plan;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) plan.output += buffer;
  const int status = pclose(pipe);
  // clingo's exit code: 10 a model, 20 none, 30 an optimum found (10 + 20); 127 not found.
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    throw std::runtime_error("clingo is not installed (Debian package gringo)");
  plan.found = plan.output.find("OPTIMUM FOUND") != std::string::npos;
  // The last answer is the optimal one.
  const std::size_t last = plan.output.rfind("Answer:");
  if (!plan.found || last == std::string::npos) return plan;
  const std::size_t line = plan.output.find('\n', last);
  const std::string answer =
      plan.output.substr(line + 1, plan.output.find('\n', line + 1) - line - 1);
  std::map<int, Step> by_time;
  const std::regex act(
      R"(act\((\d+),(pick|place_on|place_on_table)\(([^,()]+)(?:,([^,()]+))?\)\))");
  for (auto it = std::sregex_iterator(answer.begin(), answer.end(), act);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const int t = std::stoi(m[1]);
    const std::string kind = m[2];
    if (kind == "pick") {
      by_time[t] = Step{kb::Pick{m[3]}};
    } else if (kind == "place_on") {
      by_time[t] = Step{kb::PlaceOn{m[3], m[4]}};
    } else {
      by_time[t] = Step{kb::PlaceOnTable{m[3], 0, 0}};
    }
  }
  for (auto& [t, s] : by_time) plan.steps.push_back(std::move(s));
  return plan;
}

}  // namespace scenekb::planning
