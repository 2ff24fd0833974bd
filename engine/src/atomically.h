// EngineImpl::atomically: the all-or-nothing wrapper of every mutating operation.
#pragma once

#include <exception>

#include "engine_impl.h"

namespace scenekb::engine::internal {

template <class Body, class Undo>
auto EngineImpl::atomically(Body&& body, Undo&& undo) -> decltype(body()) {
  const std::size_t issues = runtime_issues_.size();
  const std::uint64_t dropped = runtime_issues_dropped_;
  try {
    return body();
  } catch (...) {
    try {
      undo();
      rebuild();
      runtime_issues_.erase(runtime_issues_.begin() + static_cast<long>(issues),
                            runtime_issues_.end());
      runtime_issues_dropped_ = dropped;
    } catch (const std::exception& e) {
      failed_ = true;
      failure_ = e.what();
    } catch (...) {
      failed_ = true;
      failure_ = "an exception of unknown type";
    }
    throw;
  }
}

}  // namespace scenekb::engine::internal
