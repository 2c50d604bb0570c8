#pragma once
// Which of a contact's bumper readings are haptic ground truth (ExplorerParams::
// contact_settle_distance_m). Eq. (9) fuses F(nu), the force needed to pass through the obstacle
// at cell nu. A stalk patch or a cloth yields gradually: while the plate enters it, each stalk
// that bends against the plate adds to the reading, so over the first 0.1-0.2 m of contact the
// reading rises towards the force needed to pass (dense grass: ~1 N at 0.05 m, ~2.4 N past 0.2 m;
// test/sim/outdoor_push_test.cpp). A reading taken while the contact settles is only a lower
// bound of F(nu): above F_trav it already says "untraversable" (eq. 2) and is ground truth; at or
// below F_trav it says nothing and is dropped. Once the bumper has moved settle_distance_m from
// where the contact began, every reading is ground truth. A rigid object stalls the robot at
// once: its readings above F_trav are all kept. A part of the Explorer facade, not a stable API.

#include <Eigen/Core>

namespace haptic_exploration::detail {

class ContactSettling {
 public:
  /// settle_distance_m [m]; 0: every contact reading is ground truth (eq. 9 as written).
  /// @throw std::invalid_argument if it is negative or not finite.
  explicit ContactSettling(double settle_distance_m = 0.0);

  /// A reading in contact (at or above the contact force, while probing) with the centre of the
  /// bumper's front edge at bumper_xy [m, map frame]: whether it is ground truth. A contact begins
  /// with the first reading after end(), or after the bumper moved more than settle_distance_m
  /// since the previous contact reading (the plate was free over that stretch).
  bool isGroundTruth(const Eigen::Vector2d& bumper_xy, double force_N, double traversable_force_N);

  /// The contact is over (the reflex stopped probing, the mission restarted).
  void end() { in_contact_ = false; }

 private:
  double settle_distance_m_ = 0.0;
  bool in_contact_ = false;
  bool settled_ = false;
  Eigen::Vector2d start_xy_ = Eigen::Vector2d::Zero();  // where the contact began
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();   // the previous contact reading
};

}  // namespace haptic_exploration::detail
