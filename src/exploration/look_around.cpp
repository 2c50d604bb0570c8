#include "haptic_exploration/exploration/detail/look_around.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace haptic_exploration::detail {

LookAround::LookAround(double rate_radps) : rate_radps_(rate_radps) {
  if (!std::isfinite(rate_radps) || rate_radps < 0.0) {
    throw std::invalid_argument("LookAround: rate_radps must be finite and >= 0, got " +
                                std::to_string(rate_radps));
  }
}

bool LookAround::start(double now_s, std::optional<CellIndex> visited_goal) {
  if (rate_radps_ <= 0.0) return false;
  active_ = true;
  goal_ = visited_goal;
  end_s_ = now_s + 2.0 * M_PI / rate_radps_;
  return true;
}

LookAround::Step LookAround::step(double now_s) {
  Step s;
  if (!active_) return s;
  if (now_s < end_s_) {
    s.turning = true;
    return s;
  }
  active_ = false;
  s.ended = true;
  s.visited_goal = goal_;
  goal_.reset();
  return s;
}

void LookAround::hold(double held_s) { end_s_ += held_s; }

void LookAround::cancel() {
  active_ = false;
  goal_.reset();
}

}  // namespace haptic_exploration::detail
