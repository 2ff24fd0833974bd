#include "explain_command.h"

#include <ostream>

#include "rule_inputs.h"
#include "validators.h"

namespace scenekb::cli {

namespace {

class ExplainCommand : public Command {
 public:
  explicit ExplainCommand(bool why_not) : why_not_(why_not) {}
  [[nodiscard]] std::string name() const override { return why_not_ ? "why-not" : "explain"; }
  [[nodiscard]] std::string summary() const override {
    return why_not_ ? "why an atom does not hold" : "why a fact holds";
  }
  void declare(CLI::App& app) override {
    inputs_.declare(app);
    app.add_option(
           "atom", atom_,
           std::string("a ground atom such as '") + (why_not_ ? "on(b3, b1)" : "on(b2, b1)") + "'")
        ->required();
    if (!why_not_) inputs_.limits.declare_explain_depth(app, "--depth");
  }
  int run(Io& io) override {
    inputs_.limits.require_valid(io.err);
    LoadedRules loaded(inputs_.limits);
    if (!loaded.read(inputs_.rules, inputs_.facts, io.err)) return 1;
    // Checked before the facts are applied, interned only after: a symbol interned first
    // would change the names fresh identifiers take (`new ?obj` skips symbols in use).
    check_atom(atom_, loaded, io.err);
    if (!loaded.apply_facts(io.err)) return 1;
    const engine::Atom atom = parse_atom(atom_, loaded, io.err);
    engine::Engine& e = loaded.engine();
    if (why_not_) {
      io.out << e.why_not(atom).to_string();
      return written(io.out, io.err) ? 0 : 1;
    }
    auto f = e.find(atom);
    if (!f || !e.is_in(*f)) {
      io.out << e.format(atom) << " does not hold; 'scenekb why-not' says which condition fails\n";
      written(io.out, io.err);
      return 1;
    }
    io.out << e.explain(*f).to_string();
    return written(io.out, io.err) ? 0 : 1;
  }

 private:
  bool why_not_;
  RuleInputs inputs_;
  std::string atom_;
};

}  // namespace

std::unique_ptr<Command> explain_command() { return std::make_unique<ExplainCommand>(false); }
std::unique_ptr<Command> why_not_command() { return std::make_unique<ExplainCommand>(true); }

}  // namespace scenekb::cli
