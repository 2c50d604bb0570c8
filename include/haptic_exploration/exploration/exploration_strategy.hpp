#pragma once
// The goal choice of Algorithm 2, eq. (22)-(26), on dense layers:
//   explore  (eq. 23): the closest (by path cost, one Dijkstra) representative of the clusters
//            (Algorithm 1) of reachable traversable cells with I_model > 0;
//   probe-init (eq. 26): else, while the predictor is not learned, the closest apparent obstacle;
//   probe-entropy (eq. 25): else the apparent obstacle of highest I_predict, if above I_thr
//            (by default the cheapest within probe_entropy_tolerance_nat of the highest);
//   passage (explore_through_passable_obstacles, on by default): else the closest apparent
//            obstacle learned passable near unobserved cells;
//   finished: else.
// As eq. (22) says, the predictor branch is taken whenever no geometric goal exists, also when
// informative cells remain but all their clusters are below n_cl^thr (Algorithm 2's line 9 would
// finish in that case instead).
// Around a prediction goal the cells within prediction_goal_clearance_m are treated as traversable
// for its path (Section 4.5), so the robot can approach and push into it; likewise, a robot that
// stands inside an apparent obstacle (pushing through it) may leave through the apparent-obstacle
// cells within that radius around it.
// Beyond the paper (as explore_lite does): goals that prove unreachable (reportFailure) or make no
// progress within a timeout (reportProgress) are blacklisted for a while and the next goal is
// taken; probe goals sampled without their entropy falling (reportProbed) stay blacklisted for the
// mission; every decision carries a reason for logs and topics.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/information_gain.hpp"

namespace haptic_exploration {

struct ExplorationStrategyParams {
  /// I^thr_predict: minimum prediction-model information for a probe goal [nat] (Table 3: 0.26).
  double prediction_entropy_threshold_nat = 0.26;
  /// d_cl of Algorithm 1 [m] (Table 3: 1 m).
  double cluster_radius_m = 1.0;
  /// n_cl^thr of Algorithm 1: clusters with more members are kept (Table 3: 10).
  int min_cluster_size = 10;
  /// eq. (25) up to this tolerance [nat]: of the apparent obstacles whose I_predict lies within
  /// it of the highest, the cheapest to reach is the goal (0: the paper's argmax, ties by cost).
  /// Not in the paper: GP entropies that differ by hundredths of a nat say the same about what
  /// a touch would teach, and the strict argmax walks the robot across the map between them
  /// (docs/evaluation.md, "Beyond eq. (25)": with passages below, measured against 0).
  double probe_entropy_tolerance_nat = 0.1;
  /// eq. (25) ranks a cell by the mean I_predict of the apparent obstacles within this radius
  /// of it [m] (those without haptic ground truth), rather than by its own: a reading belongs to
  /// every cell under the bumper's front edge (0.3 m wide; r_hist of Table 3 is half of it), so
  /// a curtain's end cell, whose plate would press the door post beside it, is worth less than
  /// its middle. 0: the cell's own I_predict, as in the paper. Which cells are left above I_thr
  /// (Algorithm 2's end) does not change.
  double probe_footprint_radius_m = 0.0;
  /// Where Algorithm 2 would finish, walk into the closest apparent obstacle the GP surely
  /// predicts passable with unobserved cells near it (a curtain learned from its colour, with
  /// unexplored space behind it): not in the paper, whose I_model (eq. 8) cannot see past it.
  bool explore_through_passable_obstacles = true;
  /// ... an apparent obstacle with an unobserved cell this close [m]: the robot's length, so
  /// that standing in it the camera sees past it.
  double passage_reach_m = 0.5;
  /// ... where that unobserved cell belongs to a connected unobserved region of at least this
  /// area [m^2], or to one that reaches the map's edge (unexplored space goes on there): the
  /// space behind a closed-off curtain, not the ground hidden between the stalks of a grass patch
  /// or behind a rock, which would send the robot into the grass beside every unobserved spot.
  /// 0: any unobserved cell.
  double passage_min_unknown_m2 = 1.0;
  /// Cells within this distance of a prediction goal are cleared as traversable for its path
  /// (Section 4.5) [m]; not in Table 3: half the ~0.4 m robot plus a cell.
  double prediction_goal_clearance_m = 0.25;
  /// A blacklisted goal is skipped for this long [s]: long enough that a goal the robot has
  /// looked around from, or failed to reach, does not come back while the mission goes on.
  double blacklist_duration_s = 600.0;
  /// Candidates this close to a blacklisted goal are skipped too [m] (clusters shift a little
  /// from one map update to the next).
  double blacklist_radius_m = 0.5;
  /// A probe that is over (reportProbed) keeps probe candidates this close out for good [m].
  /// It measured the cells under the bumper's front (0.3 m wide), not the whole disc that
  /// blacklist_radius_m clears around a goal that could not be reached.
  double probe_blacklist_radius_m = 0.5;
  /// reportProgress() blacklists the goal when the distance to it has not shrunk by
  /// min_progress_m within this time [s].
  double progress_timeout_s = 30.0;
  /// [m], see progress_timeout_s.
  double min_progress_m = 0.1;
  /// Geometric goals closer than this to the robot are skipped [m]: the robot already stands
  /// there, so a zero-length goal would be chosen again and again (a camera with a limited field
  /// of view may not see all of a cell's observable neighbourhood at once).
  double min_goal_distance_m = 0.25;
  /// Candidates kept in ExplorationDecision::candidates (closest / most informative first).
  int max_reported_candidates = 100;
  /// Used when StrategyInputs::information_gain is empty and an elevation layer is given
  /// (resolution_m is taken from the inputs).
  InformationGainParams information_gain;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of ExplorationStrategyParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ExplorationStrategyParams& p) {
  v("prediction_entropy_threshold_nat", p.prediction_entropy_threshold_nat);
  v("probe_entropy_tolerance_nat", p.probe_entropy_tolerance_nat);
  v("probe_footprint_radius_m", p.probe_footprint_radius_m);
  v("explore_through_passable_obstacles", p.explore_through_passable_obstacles);
  v("passage_reach_m", p.passage_reach_m);
  v("passage_min_unknown_m2", p.passage_min_unknown_m2);
  v("cluster_radius_m", p.cluster_radius_m);
  v("min_cluster_size", p.min_cluster_size);
  v("prediction_goal_clearance_m", p.prediction_goal_clearance_m);
  v("blacklist_duration_s", p.blacklist_duration_s);
  v("blacklist_radius_m", p.blacklist_radius_m);
  v("probe_blacklist_radius_m", p.probe_blacklist_radius_m);
  v("progress_timeout_s", p.progress_timeout_s);
  v("min_progress_m", p.min_progress_m);
  v("min_goal_distance_m", p.min_goal_distance_m);
  v("max_reported_candidates", p.max_reported_candidates);
  visitNamespace(v, "information_gain", p.information_gain);
}

/// Dense layers of one decision. All non-empty layers must share the geometry of `traversable`.
struct StrategyInputs {
  /// p-hat of eq. (4) thresholded: 1 = the robot may plan through the cell.
  GridLayer<std::uint8_t> traversable;
  /// p_geom of eq. (5): -1 unknown, 0 apparent obstacle, 1 free. Empty: no apparent obstacles.
  GridLayer<std::int8_t> geometric;
  /// c_d of eq. (20) per cell (>= 0). Empty: zero.
  GridLayer<float> penalty;
  /// I_model of eq. (8). Empty: computed from `elevation` (if given), else no explore goals.
  GridLayer<float> information_gain;
  /// Elevation [m], NaN unknown; only read when information_gain is empty.
  GridLayer<float> elevation;
  /// I_predict [nat] (eq. 13) of apparent obstacles without haptic ground truth, NaN elsewhere.
  /// Empty: no entropy goals.
  GridLayer<float> predicted_entropy;
  /// Whether the predictor P is learned (eq. 24).
  bool predictor_learned = false;
  /// nu_robot, the robot's cell.
  CellIndex robot{};
  /// Clock [s] (sim or wall time) for the blacklist.
  double now_s = 0.0;
  /// d_nu [m].
  double resolution_m = 0.05;
};

enum class DecisionReason { kExplore, kProbeInit, kProbeEntropy, kFinished, kBlocked };

/// Name for logs and topics: "explore", "probe_init", "probe_entropy", "finished", "blocked".
const char* toString(DecisionReason reason);

struct GoalCandidate {
  CellIndex cell{};
  double cost = std::numeric_limits<double>::infinity();  ///< path cost from the robot
  double value = 0.0;  ///< I_model [bit-ish units of eq. 7] or I_predict [nat]
  bool blacklisted = false;
};

struct ExplorationDecision {
  DecisionReason reason = DecisionReason::kFinished;
  CellIndex goal{};             ///< valid when hasGoal()
  std::vector<CellIndex> path;  ///< robot cell to goal inclusive
  double cost = 0.0;            ///< eq. (21) cost of `path`
  double value = 0.0;           ///< value of the chosen candidate
  /// Cells treated as traversable for a prediction goal's path (Section 4.5).
  std::vector<CellIndex> cleared;
  /// Candidates of the branch that decided, for visualisation.
  std::vector<GoalCandidate> candidates;
  /// Why, in words (e.g. "robot outside the map", "all 3 goals blacklisted").
  std::string detail;
  /// Goals skipped because they are blacklisted (with kBlocked: every goal left was tried).
  std::size_t blacklisted_goals = 0;
  /// Without a goal: the apparent-obstacle cells eq. (25) still ranks (I_predict > I_thr) or,
  /// before the predictor is learned, eq. (26) still asks to touch, none of which could be made
  /// a goal (tried and blacklisted, or unreachable). With kFinished, 0 means Algorithm 2's
  /// condition holds on every apparent obstacle; more means it ended on obstacles it could not
  /// probe.
  std::size_t unresolved_obstacles = 0;
  /// Without a goal: something is left to explore or probe, but no path from the robot reaches
  /// it.
  bool unreachable_work = false;
  /// kExplore into an apparent obstacle learned passable (a passage, not eq. 23): the robot
  /// pushes through it and past the goal, so the caller reports it visited (reportVisited) once
  /// a reflex has taken over on the way or the goal is reached.
  bool passage = false;

  bool hasGoal() const {
    return reason == DecisionReason::kExplore || reason == DecisionReason::kProbeInit ||
           reason == DecisionReason::kProbeEntropy;
  }
};

/// Which candidates a blacklist entry keeps out: a probe that failed at an obstacle says
/// nothing about exploring the free cells next to it, and the reverse.
enum class GoalKind { kAny, kExplore, kProbe };

struct BlacklistEntry {
  CellIndex cell{};
  double until_s = 0.0;
  GoalKind kind = GoalKind::kAny;
  /// true: the goal was reached and looked around from (done, not failed): a blacklisted
  /// explore goal of this kind does not keep the mission from finishing by the I_thr rule.
  bool visited = false;
  /// Candidates within this distance of `cell` are kept out [m].
  double radius_m = 0.0;
};

class ExplorationStrategy {
 public:
  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit ExplorationStrategy(ExplorationStrategyParams params = {});

  /// Next goal (Algorithm 2 lines 9-20 with eq. 22-26).
  /// Defined outcomes: an empty map, no traversable cell or a robot outside the map -> kBlocked;
  /// candidate goals that are all blacklisted -> kBlocked (retry later); nothing reachable left to
  /// explore or probe -> kFinished (unreachable informative cells or obstacles are no goals);
  /// only tried probe goals and visited explore goals left once learned -> kFinished. A kFinished
  /// decision counts the obstacles it ended on in unresolved_obstacles.
  /// The clock going backwards clears the blacklist and the progress tracking.
  /// @throw std::invalid_argument on a non-finite now_s, a bad resolution_m, layers whose
  ///        geometry differs from `traversable`, or a NaN/negative penalty.
  ExplorationDecision decide(const StrategyInputs& inputs);

  /// Progress on the goal of the last decision: the robot's distance to it [m] at now_s.
  /// Returns true when the goal made no progress for progress_timeout_s: it has been blacklisted
  /// and the caller should decide() again. No tracked goal: false.
  bool reportProgress(double distance_to_goal_m, double now_s);
  /// The goal could not be reached (planner or controller failure): blacklist it, for goals of
  /// its kind when it is the tracked goal of the last decision, else for every kind.
  void reportFailure(CellIndex goal, double now_s);
  /// The probe at the goal is over (the reflex sampled and backed off, or the robot reached the
  /// goal): blacklist it for probe goals until clearBlacklist() or a clock reset, not for
  /// blacklist_duration_s. Probing there again would push the same front and measure the same
  /// cells, so cells around it still above I_thr count as tried for Algorithm 2's end
  /// (ExplorationDecision::unresolved_obstacles).
  void reportProbed(CellIndex goal, double now_s);
  /// The goal was reached: stop tracking it.
  void reportReached();
  /// The goal was reached and its surroundings seen: blacklist it as done (see
  /// BlacklistEntry::visited), so cells the camera cannot see from there do not recall it.
  void reportVisited(CellIndex goal, double now_s);
  void clearBlacklist();
  /// The robot was held still for `held_s` (paused, camera silent): the tracked goal's progress
  /// timer resumes where it stopped, so standing still on command is not a goal's failure.
  void holdTimers(double held_s);
  bool isBlacklisted(CellIndex cell, double now_s) const;
  const std::vector<BlacklistEntry>& blacklist() const { return blacklist_; }
  /// Changes I_thr (eq. 25) at run time; the blacklist and the goal tracking stay.
  /// @throw std::invalid_argument naming the field (nothing changed) if it is not finite.
  void setPredictionEntropyThreshold(double threshold_nat);
  const ExplorationStrategyParams& params() const { return params_; }

 private:
  void observeClock(double now_s);
  // Blacklisted for candidates of `kind` (kAny: by any entry; failures_only: by an entry that
  // is not `visited`)?
  bool isBlacklistedFor(CellIndex cell, double now_s, GoalKind kind, bool failures_only) const;
  void trackGoal(const ExplorationDecision& decision, double now_s);

  ExplorationStrategyParams params_;
  std::vector<BlacklistEntry> blacklist_;
  bool has_clock_ = false;
  double last_now_s_ = 0.0;
  // Goal tracking for reportProgress.
  bool tracking_ = false;
  CellIndex tracked_goal_{};
  GoalKind tracked_kind_ = GoalKind::kAny;
  double best_distance_m_ = std::numeric_limits<double>::infinity();
  double last_progress_s_ = 0.0;
  double resolution_m_ = 0.05;
  // Reused when I_model is computed from the elevation (keeps its ray tree and buffers).
  std::unique_ptr<InformationGainField> gain_field_;
};

}  // namespace haptic_exploration
