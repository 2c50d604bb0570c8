#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kNoPath:
      return "no_path";
  }
  return "unknown";
}

namespace detail {

GridAStar& threadLocalAStar() {
  thread_local GridAStar workspace;
  return workspace;
}

}  // namespace detail

}  // namespace haptic_exploration
