#include "scenekb/engine/builtins.h"

#include <algorithm>
#include <stdexcept>

#include "program.h"

namespace scenekb::engine {

Builtins::Builtins() {
  for (const internal::CoreFunction& f : internal::core_functions()) {
    entries_.emplace(f.name, Entry{f.arity, {}});
  }
}

void Builtins::add(std::string name, int arity, BuiltinFunction function) {
  if (is_core(name)) throw std::invalid_argument("cannot redefine core built-in '" + name + "'");
  if (!function) throw std::invalid_argument("built-in '" + name + "' has no function");
  entries_[std::move(name)] = Entry{arity, std::move(function)};
}

const Builtins::Entry* Builtins::find(std::string_view name) const {
  auto it = entries_.find(std::string(name));
  return it == entries_.end() ? nullptr : &it->second;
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
