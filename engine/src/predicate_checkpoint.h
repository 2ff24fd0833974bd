// A rollback guard for the predicate table: compiling a rule declares the predicates it
// names, and a rule that is then rejected must leave no trace of them. Internal to the
// engine.
#pragma once

#include <cstddef>

#include "engine_impl.h"

namespace scenekb::engine::internal {

// Restores the predicate table if compilation throws, so a rejected rule leaves no trace.
class PredicateCheckpoint {
 public:
  explicit PredicateCheckpoint(EngineImpl& engine)
      : engine_(engine), size_(engine.predicates_.size()) {}
  ~PredicateCheckpoint();
  PredicateCheckpoint(const PredicateCheckpoint&) = delete;
  PredicateCheckpoint& operator=(const PredicateCheckpoint&) = delete;
  void commit() { committed_ = true; }

 private:
  EngineImpl& engine_;
  std::size_t size_;
  bool committed_ = false;
};

}  // namespace scenekb::engine::internal
