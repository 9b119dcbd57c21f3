// OMPL's MotionValidator keeps its valid/invalid motion counters as plain unsigned ints, and
// OMPL's parallel planners (pRRT, PRM, CForest) call checkMotion from several threads at once.
// Our validators increment them atomically (the GCC/Clang builtin on the plain int), so no
// count is lost and ThreadSanitizer sees no race. OMPL's getters read them plainly: read them
// when no motion check is running, as dmg bench does after each solve().
#pragma once

namespace dmg::detail {

inline void countMotion(unsigned int& counter) {
  __atomic_fetch_add(&counter, 1u, __ATOMIC_RELAXED);
}

}  // namespace dmg::detail
