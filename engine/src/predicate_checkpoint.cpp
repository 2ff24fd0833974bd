#include "predicate_checkpoint.h"

namespace scenekb::engine::internal {

PredicateCheckpoint::~PredicateCheckpoint() {
  if (committed_) return;
  while (engine_.predicates_.size() > size_) {
    engine_.predicate_ids_.erase(engine_.predicates_.back().name);
    engine_.predicates_.pop_back();
  }
}

}  // namespace scenekb::engine::internal
