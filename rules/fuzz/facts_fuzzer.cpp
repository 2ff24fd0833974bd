// libFuzzer target: any text as a facts file (JSON lines when it starts with '{', else YAML)
// gives diagnostics or facts, never a crash; facts that read without error and go into an
// engine are written back by to_json_line and format, and both read back as the same facts.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "scenekb/engine/engine.h"
#include "scenekb/rules/facts_file.h"

namespace {

std::set<std::string> texts(const scenekb::engine::Engine& e) {
  std::set<std::string> out;
  for (scenekb::engine::FactId f : e.facts()) out.insert(e.format(e.atom(f)));
  return out;
}

std::set<std::string> read_back(const std::string& name, const std::string& text) {
  scenekb::rules::Diagnostics d;
  scenekb::rules::FactsFile facts = scenekb::rules::parse_facts(name, text, d);
  if (d.has_errors()) __builtin_trap();  // what eval writes must read back without error
  scenekb::engine::Engine e;
  scenekb::rules::apply_facts(std::move(facts), e);
  return texts(e);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  scenekb::rules::Diagnostics d;
  scenekb::rules::FactsFile facts = scenekb::rules::parse_facts("fuzz", text, d);
  if (d.has_errors()) return 0;
  scenekb::engine::Engine e;
  try {
    scenekb::rules::apply_facts(std::move(facts), e);
  } catch (const scenekb::engine::EngineError&) {
    return 0;  // e.g. one predicate with two arities: the engine refuses, typed
  }
  const std::set<std::string> expected = texts(e);
  std::string json;
  std::string yaml = "facts:\n";
  for (scenekb::engine::FactId f : e.facts()) {
    json += scenekb::rules::to_json_line(e, e.atom(f)) + "\n";
    std::string quoted = "'";
    for (char c : e.format(e.atom(f))) quoted += c == '\'' ? std::string("''") : std::string(1, c);
    yaml += "  - " + quoted + "'\n";
  }
  if (!expected.empty() && read_back("fuzz.jsonl", json) != expected) __builtin_trap();
  if (read_back("fuzz.yaml", yaml) != expected) __builtin_trap();
  return 0;
}
