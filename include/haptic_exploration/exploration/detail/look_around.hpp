#pragma once
// The Explorer's look-around (ExplorerParams::look_around_rate_radps): the forward camera sees
// 87 deg while eq. (8) assumes the robot sees all around a goal, so at the start and on reaching
// an exploration goal the robot turns one full circle on the spot before it chooses again. A
// part of the Explorer facade, not a stable API.

#include <optional>

#include "haptic_exploration/common/cell_index.hpp"

namespace haptic_exploration::detail {

class LookAround {
 public:
  /// One step of the turn.
  struct Step {
    bool turning = false;  ///< still turning: command the turn rate
    bool ended = false;    ///< the turn ended at this step (reported once)
    /// With `ended`: the exploration goal the turn was started at, to be reported visited.
    std::optional<CellIndex> visited_goal;
  };

  /// `rate_radps` [rad/s]: a full circle takes 2 pi / rate_radps; 0 disables the look-around.
  /// @throw std::invalid_argument if rate_radps is negative or not finite.
  explicit LookAround(double rate_radps = 0.0);

  /// Starts a full turn at now_s (a turn under way starts over). `visited_goal`: the goal just
  /// reached, reported when the turn ends. Returns false and changes nothing when disabled.
  bool start(double now_s, std::optional<CellIndex> visited_goal);
  /// At now_s (not before the start): turning until the circle is complete; the first step
  /// after it reports `ended` and the look-around is over. Inactive: an empty Step.
  Step step(double now_s);
  /// Time held still on command (paused, camera silent) does not count: the turn lasts held_s
  /// longer.
  void hold(double held_s);
  /// Ends the turn without reporting its goal (the mission restarts).
  void cancel();

  bool active() const { return active_; }
  double rateRps() const { return rate_radps_; }
  /// When the turn under way ends [s].
  double endS() const { return end_s_; }

 private:
  double rate_radps_ = 0.0;
  bool active_ = false;
  std::optional<CellIndex> goal_;
  double end_s_ = 0.0;
};

}  // namespace haptic_exploration::detail
