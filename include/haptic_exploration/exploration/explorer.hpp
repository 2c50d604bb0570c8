#pragma once
// The escape-mission facade (Algorithm 2 with the reflexes of Sec. 5.1): it owns the terrain
// model (map, haptics, learning), the goal strategy, the reflexes and the path follower, and
// turns sensor data and the robot pose into a velocity command. The ROS nodes and the headless
// mission tool both drive this one class, so what is tested here is what runs on the robot.
// Its parts, each with its own tests: the look-around (detail/look_around.hpp), the goal
// commitment and re-planning (detail/goal_commitment.hpp), the layers as the strategy sees them
// (detail/strategy_view.hpp) and the hand-off between path and reflexes
// (detail/reflex_handoff.hpp).
//
// Frames: everything is in the `map` frame (z up); the robot pose is T_map_base.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/exploration/detail/contact_settling.hpp"
#include "haptic_exploration/exploration/detail/goal_commitment.hpp"
#include "haptic_exploration/exploration/detail/look_around.hpp"
#include "haptic_exploration/exploration/exploration_strategy.hpp"
#include "haptic_exploration/exploration/frontier_strategy.hpp"
#include "haptic_exploration/exploration/mission_thresholds.hpp"
#include "haptic_exploration/exploration/reflexes.hpp"
#include "haptic_exploration/exploration/terrain_model.hpp"
#include "haptic_exploration/planning/path_follower.hpp"
#include "haptic_exploration/planning/velocity_command.hpp"

namespace haptic_exploration {

/// What drives the mission (haptic_exploration_mission --mode):
///   kProposed: Algorithm 2 with touch and learning (the paper's system);
///   kBaseline: the paper's baseline, Algorithm 2 without learning (apparent obstacles without
///              haptic truth are untraversable; terrain.learning_enabled is forced off);
///   kFrontier: explore_lite's frontier strategy (FrontierStrategy): apparent obstacles are
///              walls, nothing is learned, no bumper reading becomes haptic truth and the push
///              reflex never starts (the bumper still stops the robot at contact, reflex 2).
/// kProposed with terrain.learning_enabled = false runs as kBaseline (effectiveMode).
enum class ExplorationMode { kProposed, kBaseline, kFrontier };
/// "proposed", "baseline", "frontier".
const char* toString(ExplorationMode mode);

struct ExplorerParams {
  /// Which strategy runs (see ExplorationMode).
  ExplorationMode mode = ExplorationMode::kProposed;
  /// t_trav, F_trav and I_thr: the one copy. The Explorer sets them in terrain.geometry,
  /// terrain.haptic, terrain.predictor, strategy and reflexes (withThresholds), so the values
  /// those components carry are overwritten, and the field list below skips them.
  MissionThresholds thresholds{};
  /// Its information_gain is the one the strategy uses too (the Explorer copies it there).
  TerrainModelParams terrain{};
  ExplorationStrategyParams strategy{};
  /// explore_lite's parameters, used in mode kFrontier.
  FrontierStrategyParams frontier{};
  ReflexParams reflexes{};
  PathFollowerParams follower{};
  /// A new goal is chosen at least this often while following a path [s] (Table 2: planning at
  /// 5 Hz on the robot; the goal itself changes slowly, so 1 s keeps the CPU low).
  double replan_period_s = 1.0;
  /// Bumper readings at or above this force count as contact while pushing [N]; below it the
  /// plate is free and the reading says nothing about the cells in front of it.
  double contact_force_N = 0.2;
  /// With a distance > 0, a contact's readings are haptic ground truth once the bumper has moved
  /// this far from where the contact began; before, only those above F_trav are [m]. Entering
  /// grass or a cloth, the reading rises with every stalk that bends against the plate and is
  /// only a lower bound of the force needed to pass through (detail/contact_settling.hpp; the
  /// simulated grasses take 0.2 m to reach their push force). 0 = every contact reading, as
  /// eq. (9) is written (docs/evaluation.md measures 0.2 m: the dense grass is learned nearer its
  /// force, and the outdoor missions take longer).
  double contact_settle_distance_m = 0.0;
  /// Cells this close to the robot are plannable even when "too close" to an obstacle, so a
  /// robot that backed off next to a wall can leave [m].
  double escape_radius_m = 0.3;
  /// Where nothing is reachable from the escape disc, it is doubled up to this radius [m]
  /// before the mission ends (0 or <= escape_radius_m: never widened). The map can close a gap
  /// around a robot that walked into it while its far side was still unobserved: the robot
  /// then stands in a pocket of cells too close to obstacles, wider than escape_radius_m.
  double max_escape_radius_m = 1.2;
  /// Look-ahead along the path for the push reflex's "apparent obstacle on the path" [m].
  double obstacle_lookahead_m = 1.0;
  /// Exploration goals need at least this I_model (eq. 8). Algorithm 2 asks for I_model > 0;
  /// but a few cells the forward camera can never see (under the robot's start pose, at the
  /// foot of a wall below its field of view) give every cell within delta_sensor a tiny gain
  /// forever, and the mission would never get to probing or finish. 10 is the gain of about
  /// ten unknown cells with unknown neighbours (0.025 m^2 of unseen floor); 0 = the paper's rule.
  double min_information_gain = 10.0;
  /// Exploration goals (eq. 23) only within this distance of where the robot started the
  /// mission [m]; 0 = anywhere. In an open world (a meadow, a car park) unknown cells never run
  /// out, and Algorithm 2 probes apparent obstacles only once nothing is left to explore.
  double max_explore_distance_m = 0.0;
  /// A chosen goal is kept (its path re-planned on the fresh map) while it stays informative,
  /// for at most this long [s]; re-choosing every period lets a robot between two equally
  /// close goals dither between them and reach neither.
  double max_goal_commitment_s = 60.0;
  /// When every goal left is blacklisted (visited, unreachable or without progress) for this
  /// long, the mission finishes, as explore_lite stops when only blacklisted frontiers remain
  /// [s]; 0 = wait for the blacklist to expire instead.
  double finish_when_only_blacklisted_s = 60.0;
  /// Turn rate while blocked (looking around for a way out) [rad/s]; 0 = stand still.
  double blocked_turn_rate_radps = 0.3;
  /// The forward camera sees 87 deg, eq. (8) assumes the robot sees all around a goal: on
  /// arrival at an exploration goal (and at the start) the robot turns a full circle at this
  /// rate [rad/s] before it chooses the next goal; 0 disables the look-around.
  double look_around_rate_radps = 0.5;
  /// Empty if valid, else a message naming the first bad field (of the params as the Explorer
  /// uses them: thresholds and information gain handed to the components).
  std::string validate() const;
};

/// The config keys of ExplorerParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ExplorerParams& p) {
  v.enumeration("mode", p.mode,
                {{"proposed", ExplorationMode::kProposed},
                 {"baseline", ExplorationMode::kBaseline},
                 {"frontier", ExplorationMode::kFrontier}});
  visitNamespace(v, "thresholds", p.thresholds);
  // The components' copies of the thresholds and of the information gain are set from the
  // one above: they are no keys of their own.
  SkippingVisitor<V> components(
      v, {"terrain/geometry/max_step_height_m", "terrain/haptic/traversable_force_N",
          "terrain/predictor/traversable_force_N", "terrain/predictor/entropy_threshold_nat",
          "strategy/prediction_entropy_threshold_nat", "strategy/information_gain",
          "reflexes/traversable_force_N"});
  visitNamespace(components, "terrain", p.terrain);
  visitNamespace(components, "strategy", p.strategy);
  visitNamespace(components, "frontier", p.frontier);
  visitNamespace(components, "reflexes", p.reflexes);
  visitNamespace(components, "follower", p.follower);
  v("replan_period_s", p.replan_period_s);
  v("contact_force_N", p.contact_force_N);
  v("contact_settle_distance_m", p.contact_settle_distance_m);
  v("escape_radius_m", p.escape_radius_m);
  v("max_escape_radius_m", p.max_escape_radius_m);
  v("obstacle_lookahead_m", p.obstacle_lookahead_m);
  v("min_information_gain", p.min_information_gain);
  v("max_explore_distance_m", p.max_explore_distance_m);
  v("max_goal_commitment_s", p.max_goal_commitment_s);
  v("finish_when_only_blacklisted_s", p.finish_when_only_blacklisted_s);
  v("blocked_turn_rate_radps", p.blocked_turn_rate_radps);
  v("look_around_rate_radps", p.look_around_rate_radps);
}

/// `params` with `thresholds` stored and set in every component that uses them (terrain
/// geometry, haptic map and predictor, strategy, reflexes), and terrain.information_gain copied
/// to the strategy; not validated.
ExplorerParams withThresholds(ExplorerParams params, const MissionThresholds& thresholds);

/// The mode the Explorer runs: params.mode, except kProposed with terrain.learning_enabled off,
/// which is the baseline (the nodes' `learning` switch).
ExplorationMode effectiveMode(const ExplorerParams& params);

/// Whether the sensors still deliver, as the caller judges it (the ROS node watches the arrival
/// of messages on the wall clock; a simulation that lags must not look like a dead sensor).
struct SensorHealth {
  /// false: the map no longer updates, so the robot stands still until clouds come back.
  bool camera_alive = true;
  /// false: learning pauses (no haptic samples, no probing goals, no push or sampling reflex,
  /// apparent obstacles without haptic truth are not planned through); exploration goes on.
  bool bumper_alive = true;
};

enum class ExplorerState { kRunning, kPaused, kFinished, kStopped };
/// "running", "paused", "finished", "stopped".
const char* toString(ExplorerState state);

struct ExplorerStatus {
  ExplorerState state = ExplorerState::kRunning;
  DecisionReason reason = DecisionReason::kBlocked;  ///< of the latest decision
  ReflexMode reflex = ReflexMode::kFollowPath;
  std::string detail;  ///< the latest decision's explanation
  bool has_goal = false;
  Eigen::Vector2d goal_map = Eigen::Vector2d::Zero();
  double observed_area_m2 = 0.0;
  std::size_t haptic_readings = 0;   ///< bumper readings fused into the haptic model
  std::size_t haptic_cells = 0;      ///< cells with haptic ground truth
  std::size_t training_samples = 0;  ///< training cells (eq. 11; ForcePredictor::trainingSize)
  std::size_t decisions = 0;         ///< goal decisions taken
  std::size_t samplings = 0;         ///< times the sampling reflex triggered
  /// Distance the base travelled in the plane while the mission ran [m]: the sum of the steps
  /// between consecutive update() positions (the Explore-Bench path length).
  double path_length_m = 0.0;
  bool looking_around = false;  ///< turning on the spot at a reached goal
  bool operator_goal = false;   ///< driving to goTo()'s goal, not exploring
  bool camera_alive = true;     ///< see SensorHealth
  bool bumper_alive = true;     ///< see SensorHealth
  double last_update_s = 0.0;
};

class Explorer {
 public:
  /// @throw std::invalid_argument naming the bad field.
  explicit Explorer(ExplorerParams params = {});

  /// A coloured cloud in the sensor frame and the sensor pose in the map frame.
  void addCloud(const Eigen::Isometry3d& T_map_sensor, const ColoredPointCloud& cloud_sensor,
                double stamp_s);
  /// A calibrated bumper force and the bumper pose. It feeds the reflexes always and the haptic
  /// model while pushing into or sampling an obstacle; ignored while the bumper is declared dead
  /// (setSensorHealth). @throw std::invalid_argument on NaN.
  void addBumperForce(const Eigen::Isometry3d& T_map_bumper, double force_N, double stamp_s);

  /// One control step: refreshes the layers when due, decides (Alg. 2), runs the reflexes and
  /// the path follower. Returns the velocity command for the base. A NaN pose stops the robot.
  /// A clock going backwards (sim reset) resets the reflexes, the goal and the blacklist.
  VelocityCommand update(const Eigen::Isometry3d& T_map_base, double now_s);

  void pause();
  void resume();
  /// Ends the mission (the robot stands still until reset()).
  void stop();
  /// Drives to `goal_map` (an operator's goal: rviz's 2D Nav Goal, ~return_home) instead of
  /// exploring, planned from the next update()'s pose with the mission's A* and cost (eq. 4:
  /// obstacles predicted traversable are pushed through, with the reflexes). Starts a paused
  /// or finished mission. At the goal the explorer pauses with status().detail saying so; a goal
  /// without a path (unknown, blocked, unreachable) pauses it likewise. resume() returns to
  /// exploring. @throw std::invalid_argument for a non-finite goal, std::logic_error when
  /// stopped.
  void goTo(const Eigen::Vector2d& goal_map);
  /// Where the mission started (the first update()'s position), if it has.
  std::optional<Eigen::Vector2d> startPosition() const;
  /// Forgets the map, the haptic model, the predictor and the mission state.
  void reset();

  /// Passive (a replay of recorded sensors): the explorer maps and learns from what the
  /// sensors saw but never drives. update() refreshes the layers and predictions every
  /// replan_period_s and returns a zero command; since the recorded run's reflex state is not
  /// in a recording, every bumper force at or above contact_force_N is haptic ground truth (live,
  /// only contact while pushing or sampling is). Kept by reset().
  void setPassive(bool passive);
  bool passive() const { return passive_; }

  /// Applies new t_trav, F_trav and I_thr at once, keeping the map, the haptic cells and the
  /// training set: the layers (p_geom, p_haptic, p_predict, eq. 4) are refreshed here and the
  /// next update() decides afresh. @throw std::invalid_argument naming the field (nothing
  /// changed) if the values make ExplorerParams invalid, e.g. F_trav <= 0 or not below
  /// terrain.max_training_force_N.
  void setThresholds(const MissionThresholds& thresholds);
  const MissionThresholds& thresholds() const { return params_.thresholds; }

  /// The camera's height above the floor for the information gain (TerrainModel::
  /// setCameraHeight), kept by reset(). @throw std::invalid_argument unless finite and > 0.
  void setCameraHeight(double camera_height_m);

  /// Tells the facade which sensors deliver (see SensorHealth); both alive at construction.
  /// A bumper dying while pushing or sampling ends that reflex.
  void setSensorHealth(const SensorHealth& health);
  const SensorHealth& sensorHealth() const { return health_; }

  /// Saves map, haptic cells and training set (TerrainModel::saveState: `path` and
  /// TerrainModel::hapticStatePath(path)). @throw std::runtime_error naming the file.
  void saveState(const std::string& path) const;
  /// Loads what saveState() wrote, so a restarted stack resumes: the layers are refreshed, the
  /// mission continues from the loaded map (goal, blacklist and reflexes start over, and the
  /// robot looks around first). On failure (a missing, malformed or foreign part, or a map and
  /// a haptic file of two different saves; see TerrainModel::loadState) throws
  /// std::runtime_error naming the file and what is wrong, with the explorer unchanged.
  void loadState(const std::string& path);

  const ExplorerStatus& status() const { return status_; }
  /// Read-only: the model changes through addCloud(), addBumperForce(), update(),
  /// setThresholds(), loadState() and reset().
  const TerrainModel& terrain() const { return terrain_; }
  const ExplorationDecision& lastDecision() const { return decision_; }
  /// The path being followed, in the map frame.
  const std::vector<Eigen::Vector2d>& path() const { return follower_.path(); }
  const ExplorerParams& params() const { return params_; }

 private:
  void decide(const Eigen::Vector2d& robot_xy, double now_s);
  // information_gain false: StrategyInputs::information_gain left empty (planning to a kept goal).
  StrategyInputs strategyInputs(const Eigen::Vector2d& robot_xy, double now_s,
                                bool information_gain = true) const;
  void startLookAround(double now_s, bool at_goal);
  bool replanToGoal(const Eigen::Vector2d& robot_xy, double now_s);
  void restartMission();
  /// The status' observed area, haptic cells and training samples from the terrain model.
  void updateModelCounts();
  void holdTimers(double held_s);
  VelocityCommand driveToOperatorGoal(const Eigen::Vector3d& pose, bool replan, double now_s);
  void endOperatorGoal(const std::string& why);

  ExplorerParams params_;
  TerrainModel terrain_;
  ExplorationStrategy strategy_;
  FrontierStrategy frontier_;
  ExplorationMode mode_;
  Reflexes reflexes_;
  PathFollower follower_;
  detail::LookAround look_around_;
  detail::GoalCommitment commitment_;
  detail::ContactSettling contact_settling_;
  ExplorationDecision decision_;
  ExplorerStatus status_;
  SensorHealth health_;
  double latest_force_N_ = 0.0;
  bool has_force_ = false;
  double last_decision_s_ = -1e18;
  bool started_ = false;
  bool passive_ = false;
  double last_passive_refresh_s_ = -1e18;
  Eigen::Vector2d start_xy_ = Eigen::Vector2d::Zero();  // robot position when started_ was set
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();   // previous running update()'s position
  double escape_radius_m_ = 0.0;  // of the last decision: params_ or widened (decide())
  bool redecide_ = false;         // thresholds or sensor health changed: choose the goal afresh
  bool probe_sampled_ = false;    // the reflex sampled since the current probe goal was chosen
  bool has_clock_ = false;
  double last_now_s_ = 0.0;
  double held_since_s_ = -1.0;          // first update of the current hold (< 0: not held)
  bool operator_goal_planned_ = false;  // goTo()'s path exists (false: plan at next update)
};

}  // namespace haptic_exploration
