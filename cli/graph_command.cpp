#include "graph_command.h"

#include <ostream>

#include "rule_inputs.h"
#include "scenekb/engine/dependency_graph.h"

namespace scenekb::cli {

namespace {

class GraphCommand : public Command {
 public:
  [[nodiscard]] std::string name() const override { return "graph"; }
  [[nodiscard]] std::string summary() const override {
    return "the dependency graph of facts and justifications";
  }
  void declare(CLI::App& app) override {
    inputs_.declare(app);
    app.add_flag("--dot", dot_, "as Graphviz DOT (the only format)")->required();
  }
  int run(Io& io) override {
    inputs_.limits.require_valid(io.err);
    LoadedRules loaded(inputs_.limits);
    if (!loaded.read(inputs_.rules, inputs_.facts, io.err) || !loaded.apply_facts(io.err)) return 1;
    io.out << engine::to_dot(loaded.engine().dependency_graph());
    return written(io.out, io.err) ? 0 : 1;
  }

 private:
  RuleInputs inputs_;
  bool dot_ = false;
};

}  // namespace

std::unique_ptr<Command> graph_command() { return std::make_unique<GraphCommand>(); }

}  // namespace scenekb::cli
