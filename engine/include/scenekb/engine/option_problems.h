// One way for an options struct to say what is wrong with it: `validate()` returns every
// problem, each naming its field, so that a constructor refuses the options with all of them
// (InvalidOptions) and a command line reports each under its own flag.
//
//     engine::OptionProblems problems = options.validate();   // {{"threshold", "must be ..."}}
//     engine::require_valid_options("LinemodSourceOptions", options.validate());
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace scenekb::engine {

struct OptionProblem {
  std::string field;    // "threshold"; a nested struct's with its path, "segmenter.min_points"
  std::string message;  // "must be within 0..1, not 1.5"
};
using OptionProblems = std::vector<OptionProblem>;

/// Appends `nested`'s problems to `to`, each field prefixed with `prefix` and a dot.
void add_nested(OptionProblems& to, std::string_view prefix, const OptionProblems& nested);

/// Options refused. what() is "Name: field message; field message".
class InvalidOptions : public std::invalid_argument {
 public:
  InvalidOptions(std::string_view options_name, OptionProblems problems);
  [[nodiscard]] const OptionProblems& problems() const { return problems_; }

 private:
  OptionProblems problems_;
};

/// @throws InvalidOptions if there is any problem.
void require_valid_options(std::string_view options_name, OptionProblems problems);

}  // namespace scenekb::engine
