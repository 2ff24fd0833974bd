#include "scenekb/engine/builtins.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "program.h"

namespace scenekb::engine {

namespace {

Parameter number(const char* name, const char* unit = "") { return {name, "number", 1, unit}; }
Parameter value(const char* name) { return {name, "any", 1, ""}; }

// What `scenekb builtins` says of the core functions (the opcodes of program.h).
Signature core_signature(std::string_view name) {
  const auto sig = [](std::vector<Parameter> p, const char* returns, const char* summary,
                      const char* group) {
    return Signature{std::move(p), returns, summary, group};
  };
  if (name == "+") return sig({number("a"), number("b")}, "number", "a + b", "arithmetic");
  if (name == "-") return sig({number("a"), number("b")}, "number", "a - b", "arithmetic");
  if (name == "*") return sig({number("a"), number("b")}, "number", "a * b", "arithmetic");
  if (name == "/") {
    return sig({number("a"), number("b")}, "number", "a / b, always a double", "arithmetic");
  }
  if (name == "neg") return sig({number("a")}, "number", "-a (written -a)", "arithmetic");
  if (name == "abs") return sig({number("a")}, "number", "|a|", "arithmetic");
  if (name == "min") return sig({number("a"), number("b")}, "number", "the smaller", "arithmetic");
  if (name == "max") return sig({number("a"), number("b")}, "number", "the larger", "arithmetic");
  if (name == "sqrt") return sig({number("a")}, "number", "the square root", "arithmetic");
  if (name == "floor") return sig({number("a")}, "number", "rounded down", "arithmetic");
  if (name == "ceil") return sig({number("a")}, "number", "rounded up", "arithmetic");
  if (name == "pow")
    return sig({number("base"), number("exponent")}, "number", "base^exponent", "arithmetic");
  if (name == "hypot") {
    return sig({number("x"), number("y"), number("z")}, "number",
               "sqrt(x^2 + y^2 [+ z^2]): 2 or 3 arguments", "arithmetic");
  }
  if (name == "sin") return sig({number("angle", "rad")}, "number", "the sine", "arithmetic");
  if (name == "cos") return sig({number("angle", "rad")}, "number", "the cosine", "arithmetic");
  if (name == "atan2") {
    return sig({number("y"), number("x")}, "number (rad)", "the angle of (x, y), as C's atan2",
               "arithmetic");
  }
  if (name == "==" || name == "!=") {
    return sig({value("a"), value("b")}, "true/false",
               "equal / not equal (numbers by value; a symbol equals only itself)", "comparison");
  }
  if (name == "<" || name == "<=" || name == ">" || name == ">=") {
    return sig({value("a"), value("b")}, "true/false",
               "numbers by value, symbols by spelling; a symbol and a number have no order",
               "comparison");
  }
  if (name == "and" || name == "or") {
    return sig({value("a"), value("b")}, "true/false", "logic (non-zero numbers are true)",
               "logic");
  }
  if (name == "not") return sig({value("a")}, "true/false", "logical not", "logic");
  return sig({}, "number", "", "core");
}

}  // namespace

int Signature::arity() const {
  return std::accumulate(parameters.begin(), parameters.end(), 0,
                         [](int n, const Parameter& p) { return n + p.slots; });
}

Builtins::Builtins() {
  for (const internal::CoreFunction& f : internal::core_functions()) {
    entries_[f.name].push_back(Entry{f.arity, {}, core_signature(f.name)});
  }
}

void Builtins::add(std::string name, Signature signature, BuiltinFunction function) {
  if (is_core(name)) throw std::invalid_argument("cannot redefine core built-in '" + name + "'");
  if (!function) throw std::invalid_argument("built-in '" + name + "' has no function");
  const int arity = signature.arity();
  std::vector<Entry>& forms = entries_[std::move(name)];
  Entry entry{arity, std::move(function), std::move(signature)};
  for (Entry& e : forms) {
    if (e.arity == arity) {
      e = std::move(entry);
      return;
    }
  }
  forms.push_back(std::move(entry));
  std::sort(forms.begin(), forms.end(),
            [](const Entry& a, const Entry& b) { return a.arity < b.arity; });
}

void Builtins::add(std::string name, int arity, BuiltinFunction function) {
  Signature s;
  s.group = "other";
  for (int i = 0; i < arity; ++i)
    s.parameters.push_back({"a" + std::to_string(i + 1), "number", 1, ""});
  if (arity >= 0) {
    add(std::move(name), std::move(s), std::move(function));
    return;
  }
  // Any number of arguments: the one form, found by name alone.
  if (is_core(name)) throw std::invalid_argument("cannot redefine core built-in '" + name + "'");
  if (!function) throw std::invalid_argument("built-in '" + name + "' has no function");
  s.parameters.push_back({"...", "any", 1, ""});
  entries_[std::move(name)] = {Entry{-1, std::move(function), std::move(s)}};
}

void Builtins::add_record(RecordDoc record) {
  std::erase_if(records_, [&](const RecordDoc& r) { return r.name == record.name; });
  records_.push_back(std::move(record));
}

const Builtins::Entry* Builtins::find(std::string_view name) const {
  auto it = entries_.find(std::string(name));
  return it == entries_.end() || it->second.empty() ? nullptr : &it->second.front();
}

const Builtins::Entry* Builtins::find(std::string_view name, int arity) const {
  auto it = entries_.find(std::string(name));
  if (it == entries_.end()) return nullptr;
  for (const Entry& e : it->second) {
    if (e.arity == arity || e.arity < 0) return &e;
  }
  return nullptr;
}

std::vector<const Builtins::Entry*> Builtins::forms(std::string_view name) const {
  std::vector<const Entry*> out;
  auto it = entries_.find(std::string(name));
  if (it == entries_.end()) return out;
  for (const Entry& e : it->second) out.push_back(&e);
  return out;
}

bool Builtins::is_core(std::string_view name) const {
  return internal::find_core_function(name) != nullptr;
}

std::vector<std::string> Builtins::names() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& [name, entry] : entries_) out.push_back(name);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace scenekb::engine
