#include "haptic_exploration/exploration/explorer.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

#include "haptic_exploration/exploration/detail/reflex_handoff.hpp"
#include "haptic_exploration/exploration/detail/strategy_view.hpp"

namespace haptic_exploration {
namespace {

std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.empty() ? std::string() : prefix + "." + message;
}

bool finitePose(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

double yawOf(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.rotation();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

std::string ExplorerParams::validate() const {
  if (const std::string m = thresholds.validate(); !m.empty()) return "thresholds." + m;
  // The components as the Explorer builds them: with the thresholds handed to them.
  const ExplorerParams used = withThresholds(*this, thresholds);
  for (const std::string& m : {prefixed("terrain", used.terrain.validate()),
                               prefixed("strategy", used.strategy.validate()),
                               prefixed("frontier", used.frontier.validate()),
                               prefixed("reflexes", used.reflexes.validate()),
                               prefixed("follower", used.follower.validate())}) {
    if (!m.empty()) return m;
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(replan_period_s)) return "replan_period_s must be finite and > 0";
  if (!non_negative(contact_force_N)) return "contact_force_N must be finite and >= 0";
  if (!non_negative(contact_settle_distance_m)) {
    return "contact_settle_distance_m must be finite and >= 0";
  }
  if (!non_negative(escape_radius_m)) return "escape_radius_m must be finite and >= 0";
  if (!non_negative(max_escape_radius_m)) return "max_escape_radius_m must be finite and >= 0";
  if (!positive(obstacle_lookahead_m)) return "obstacle_lookahead_m must be finite and > 0";
  if (!non_negative(blocked_turn_rate_radps))
    return "blocked_turn_rate_radps must be finite and >= 0";
  if (!non_negative(look_around_rate_radps))
    return "look_around_rate_radps must be finite and >= 0";
  if (!non_negative(min_information_gain)) return "min_information_gain must be finite and >= 0";
  if (!non_negative(max_explore_distance_m)) {
    return "max_explore_distance_m must be finite and >= 0";
  }
  if (!non_negative(finish_when_only_blacklisted_s)) {
    return "finish_when_only_blacklisted_s must be finite and >= 0";
  }
  if (!positive(max_goal_commitment_s)) return "max_goal_commitment_s must be finite and > 0";
  return {};
}

const char* toString(ExplorationMode mode) {
  switch (mode) {
    case ExplorationMode::kProposed:
      return "proposed";
    case ExplorationMode::kBaseline:
      return "baseline";
    case ExplorationMode::kFrontier:
      return "frontier";
  }
  return "unknown";
}

ExplorationMode effectiveMode(const ExplorerParams& params) {
  if (params.mode == ExplorationMode::kProposed && !params.terrain.learning_enabled) {
    return ExplorationMode::kBaseline;
  }
  return params.mode;
}

const char* toString(ExplorerState state) {
  switch (state) {
    case ExplorerState::kRunning:
      return "running";
    case ExplorerState::kPaused:
      return "paused";
    case ExplorerState::kFinished:
      return "finished";
    case ExplorerState::kStopped:
      return "stopped";
  }
  return "unknown";
}

Explorer::Explorer(ExplorerParams params)
    : params_([&] {
        if (const std::string m = params.validate(); !m.empty()) {
          throw std::invalid_argument("ExplorerParams: " + m);
        }
        ExplorerParams used = withThresholds(params, params.thresholds);
        // Only the proposed mode learns; the others never train or query the predictor.
        if (effectiveMode(used) != ExplorationMode::kProposed)
          used.terrain.learning_enabled = false;
        return used;
      }()),
      terrain_(params_.terrain),
      strategy_(params_.strategy),
      frontier_(params_.frontier),
      mode_(effectiveMode(params_)),
      reflexes_(params_.reflexes),
      follower_(params_.follower),
      look_around_(params_.look_around_rate_radps),
      commitment_(params_.max_goal_commitment_s, params_.finish_when_only_blacklisted_s),
      contact_settling_(params_.contact_settle_distance_m) {
  // explore_lite ranks frontiers by size and distance: I_model (eq. 8) would be wasted work.
  terrain_.setInformationGainEnabled(mode_ != ExplorationMode::kFrontier);
}

void Explorer::addCloud(const Eigen::Isometry3d& T_map_sensor,
                        const ColoredPointCloud& cloud_sensor, double stamp_s) {
  terrain_.addCloud(T_map_sensor, cloud_sensor, stamp_s);
}

void Explorer::addBumperForce(const Eigen::Isometry3d& T_map_bumper, double force_N,
                              double stamp_s) {
  if (!std::isfinite(force_N))
    throw std::invalid_argument("Explorer: bumper force_N is not finite");
  if (!finitePose(T_map_bumper))
    throw std::invalid_argument("Explorer: T_map_bumper is not finite");
  // A bumper declared dead (setSensorHealth) is not trusted: a stray reading neither triggers
  // the sampling reflex nor becomes haptic ground truth.
  if (!health_.bumper_alive) return;
  latest_force_N_ = std::max(has_force_ ? latest_force_N_ : 0.0, force_N);
  has_force_ = true;
  // Only contact while pushing into an apparent obstacle, or the 2 s sampling after the force
  // exceeded F_trav (Sec. 5.1), is haptic ground truth for the cells under the bumper edge, and
  // while the contact settles only a reading above F_trav (detail/contact_settling.hpp).
  // The frontier peer treats apparent obstacles as walls: a reading teaches it nothing.
  if (!passive_ && !detail::isProbing(reflexes_.mode())) contact_settling_.end();
  const bool contact =
      passive_ ? force_N >= params_.contact_force_N
               : detail::isHapticGroundTruth(reflexes_.mode(), force_N, params_.contact_force_N);
  if (mode_ != ExplorationMode::kFrontier && contact &&
      contact_settling_.isGroundTruth(T_map_bumper.translation().head<2>(), force_N,
                                      params_.thresholds.f_trav_N)) {
    if (terrain_.addBumperForce(T_map_bumper, force_N, stamp_s) > 0) ++status_.haptic_readings;
  }
}

void Explorer::setPassive(bool passive) {
  passive_ = passive;
  last_passive_refresh_s_ = -1e18;
  contact_settling_.end();
  if (passive_) pause();
}

void Explorer::pause() {
  if (status_.state == ExplorerState::kRunning) status_.state = ExplorerState::kPaused;
}

void Explorer::resume() {
  if (status_.state == ExplorerState::kPaused && !passive_) {
    status_.state = ExplorerState::kRunning;
    last_decision_s_ = -1e18;  // re-decide at once: the world may have changed while paused
  }
}

void Explorer::stop() {
  status_.state = ExplorerState::kStopped;
  status_.operator_goal = false;
  follower_.setPath({});
}

void Explorer::goTo(const Eigen::Vector2d& goal_map) {
  if (!goal_map.allFinite()) throw std::invalid_argument("Explorer::goTo: goal_map is not finite");
  if (status_.state == ExplorerState::kStopped) {
    throw std::logic_error("Explorer::goTo: the mission is stopped (reset() first)");
  }
  if (passive_)
    throw std::logic_error("Explorer::goTo: a passive explorer (replay) does not drive");
  status_.state = ExplorerState::kRunning;
  status_.operator_goal = true;
  status_.has_goal = true;
  status_.goal_map = goal_map;
  char detail[96];
  std::snprintf(detail, sizeof(detail), "driving to the operator goal (%.2f, %.2f)", goal_map.x(),
                goal_map.y());
  status_.detail = detail;
  operator_goal_planned_ = false;
  look_around_.cancel();
  status_.looking_around = false;
}

void Explorer::setCameraHeight(double camera_height_m) {
  terrain_.setCameraHeight(camera_height_m);
  params_.terrain.information_gain.camera_height_m = camera_height_m;
}

std::optional<Eigen::Vector2d> Explorer::startPosition() const {
  return started_ ? std::optional<Eigen::Vector2d>(start_xy_) : std::nullopt;
}

VelocityCommand Explorer::driveToOperatorGoal(const Eigen::Vector3d& pose, bool replan,
                                              double now_s) {
  const Eigen::Vector2d robot_xy = pose.head<2>();
  if (!operator_goal_planned_ || replan) {
    terrain_.refresh();
    last_decision_s_ = now_s;
    CellIndex robot, goal;
    if (terrain_.layersWithoutInformationGain().traversable.empty() ||
        !terrain_.map().tryToIndex(robot_xy, robot) ||
        !terrain_.map().tryToIndex(status_.goal_map, goal)) {
      endOperatorGoal("operator goal not reached: outside the map");
      return {};
    }
    const PlanResult plan = detail::planToGoal(strategyInputs(robot_xy, now_s, false), robot, goal,
                                               /*probe=*/false, /*clearance_m=*/0.0);
    if (plan.status != PlanStatus::kOk) {
      endOperatorGoal(std::string("operator goal not reached: ") + toString(plan.status));
      return {};
    }
    std::vector<Eigen::Vector2d> path;
    path.reserve(plan.cells.size());
    for (const CellIndex c : plan.cells) path.push_back(terrain_.map().cellCenter(c));
    follower_.setPath(std::move(path));
    operator_goal_planned_ = true;
  }
  const VelocityCommand cmd = follower_.compute(pose);
  if (follower_.status() == PathFollower::Status::kReached) {
    endOperatorGoal("reached the operator goal");
    return {};
  }
  return cmd;
}

void Explorer::endOperatorGoal(const std::string& why) {
  status_.operator_goal = false;
  status_.has_goal = false;
  status_.detail = why;
  status_.state = ExplorerState::kPaused;
  operator_goal_planned_ = false;
  follower_.setPath({});
  last_decision_s_ = -1e18;  // resume() decides at once
}

void Explorer::reset() {
  terrain_.reset();
  contact_settling_.end();
  strategy_.clearBlacklist();
  frontier_.clearBlacklist();
  reflexes_.reset();
  follower_.setPath({});
  decision_ = ExplorationDecision{};
  status_ = ExplorerStatus{};
  operator_goal_planned_ = false;
  status_.camera_alive = health_.camera_alive;
  status_.bumper_alive = health_.bumper_alive;
  latest_force_N_ = 0.0;
  has_force_ = false;
  last_passive_refresh_s_ = -1e18;
  if (passive_) status_.state = ExplorerState::kPaused;
  last_decision_s_ = -1e18;
  look_around_.cancel();
  commitment_.restart();
  started_ = false;
  redecide_ = false;
  has_clock_ = false;
  held_since_s_ = -1.0;
}

ExplorerParams withThresholds(ExplorerParams p, const MissionThresholds& t) {
  p.thresholds = t;
  p.terrain.geometry.max_step_height_m = t.t_trav_m;
  p.terrain.haptic.traversable_force_N = t.f_trav_N;
  p.terrain.predictor.traversable_force_N = t.f_trav_N;
  p.terrain.predictor.entropy_threshold_nat = t.i_thr_nat;
  p.strategy.prediction_entropy_threshold_nat = t.i_thr_nat;
  p.reflexes.traversable_force_N = t.f_trav_N;
  p.strategy.information_gain = p.terrain.information_gain;
  return p;
}

void Explorer::setThresholds(const MissionThresholds& t) {
  const ExplorerParams next = withThresholds(params_, t);
  if (const std::string m = next.validate(); !m.empty()) {
    throw std::invalid_argument("Explorer::setThresholds: " + m);
  }
  // All of next is valid, so none of the component setters below can throw.
  terrain_.setThresholds(t.t_trav_m, t.f_trav_N, t.i_thr_nat);
  strategy_.setPredictionEntropyThreshold(t.i_thr_nat);
  reflexes_.setTraversableForce(t.f_trav_N);
  params_ = next;
  terrain_.refresh();
  redecide_ = true;  // the goal was chosen under the old thresholds: choose again
}

void Explorer::setSensorHealth(const SensorHealth& health) {
  const bool bumper_died = health_.bumper_alive && !health.bumper_alive;
  // What may be planned changes with the bumper (probing, unprobed obstacles), and a map that
  // aged while the camera was silent deserves a fresh plan: choose the goal again.
  if (health.bumper_alive != health_.bumper_alive || health.camera_alive != health_.camera_alive) {
    redecide_ = true;
  }
  health_ = health;
  status_.camera_alive = health.camera_alive;
  status_.bumper_alive = health.bumper_alive;
  if (bumper_died) {
    // Pushing into or sampling an obstacle without force feedback would neither stop at a
    // rigid obstacle (reflex 2) nor teach anything: end the reflex and plan without probing.
    if (detail::isProbing(reflexes_.mode())) {
      reflexes_.reset();
      follower_.setPath({});
    }
    has_force_ = false;
  }
}

void Explorer::saveState(const std::string& path) const { terrain_.saveState(path); }

void Explorer::loadState(const std::string& path) {
  terrain_.loadState(path);  // throws with everything untouched
  restartMission();
  started_ = false;  // look around from wherever the restarted robot stands
  decision_ = ExplorationDecision{};
  status_.has_goal = false;
  if (status_.state == ExplorerState::kFinished) status_.state = ExplorerState::kRunning;
  terrain_.refresh();
  updateModelCounts();
}

void Explorer::updateModelCounts() {
  status_.observed_area_m2 = terrain_.observedAreaM2();
  status_.haptic_cells = terrain_.haptics().size();
  status_.training_samples = terrain_.predictor().trainingSize();
}

void Explorer::restartMission() {
  reflexes_.reset();
  contact_settling_.end();
  strategy_.clearBlacklist();
  frontier_.clearBlacklist();
  follower_.setPath({});
  last_decision_s_ = -1e18;
  look_around_.cancel();
  status_.looking_around = false;
  commitment_.restart();
  redecide_ = false;
  probe_sampled_ = false;
  held_since_s_ = -1.0;
  status_.operator_goal = false;
  operator_goal_planned_ = false;
}

void Explorer::holdTimers(double held_s) {
  // Time the robot stood still on command (paused, camera silent, no pose) is not time it
  // spent trying: the look-around turns for what was left of it, the goal keeps its commitment
  // and progress time, and the reflexes resume their push, sampling or back-off.
  look_around_.hold(held_s);
  commitment_.hold(held_s);
  strategy_.holdTimers(held_s);
  frontier_.holdTimers(held_s);
  reflexes_.holdTimers(held_s);
}

void Explorer::startLookAround(double now_s, bool at_goal) {
  if (look_around_.start(now_s,
                         at_goal ? std::optional<CellIndex>(decision_.goal) : std::nullopt)) {
    follower_.setPath({});
  }
}

StrategyInputs Explorer::strategyInputs(const Eigen::Vector2d& robot_xy, double now_s,
                                        bool information_gain) const {
  detail::StrategyViewOptions options;
  options.information_gain = information_gain;
  options.escape_radius_m = std::max(params_.escape_radius_m, escape_radius_m_);
  options.min_information_gain = params_.min_information_gain;
  options.max_explore_distance_m = params_.max_explore_distance_m;
  if (started_) options.explore_center = start_xy_;
  options.bumper_alive = health_.bumper_alive;
  StrategyInputs in = detail::strategyInputsFor(terrain_, robot_xy, now_s, options);
  // The frontier search tells observed from unobserved cells by the elevation.
  if (mode_ == ExplorationMode::kFrontier) {
    in.elevation = terrain_.layersWithoutInformationGain().elevation;
  }
  return in;
}

void Explorer::decide(const Eigen::Vector2d& robot_xy, double now_s) {
  last_decision_s_ = now_s;
  probe_sampled_ = false;
  ++status_.decisions;
  CellIndex robot_cell;
  if (terrain_.layers().traversable.empty() || !terrain_.map().tryToIndex(robot_xy, robot_cell)) {
    decision_ = ExplorationDecision{};
    decision_.reason = DecisionReason::kBlocked;
    decision_.detail = "no map yet";
  } else {
    escape_radius_m_ = params_.escape_radius_m;
    StrategyInputs in = strategyInputs(robot_xy, now_s);
    decision_ = mode_ == ExplorationMode::kFrontier ? frontier_.decide(in) : strategy_.decide(in);
    // Work left that no path reaches, with the robot boxed in (less floor reachable than a disc
    // of twice the escape radius): it stands in a pocket the map closed around it. A wider
    // escape disc lets it walk out the way it came; the kept goal's re-plans use the same disc
    // until the next decision. A robot that reaches the floor around it and finds the rest
    // out of reach (the baseline before a curtain) has simply finished.
    const auto boxed_in = [&](const StrategyInputs& view) {
      const double r_cells = 2.0 * escape_radius_m_ / view.resolution_m;
      return detail::boxedIn(view, static_cast<std::size_t>(3.14159 * r_cells * r_cells) + 1);
    };
    while (mode_ != ExplorationMode::kFrontier && decision_.reason == DecisionReason::kFinished &&
           decision_.unreachable_work && escape_radius_m_ > 0.0 &&
           2.0 * escape_radius_m_ <= params_.max_escape_radius_m && boxed_in(in)) {
      escape_radius_m_ *= 2.0;
      in = strategyInputs(robot_xy, now_s);
      decision_ = strategy_.decide(in);
      if (decision_.hasGoal()) {
        char widened[64];
        std::snprintf(widened, sizeof(widened), " (leaving a pocket: escape disc %.2f m)",
                      escape_radius_m_);
        decision_.detail += widened;
      }
    }
    if (decision_.reason == DecisionReason::kFinished && !health_.bumper_alive &&
        terrain_.params().learning_enabled) {
      // Only probing is left, and that needs the bumper: wait for it instead of ending the
      // mission (Alg. 2's I_thr rule is about what is known, not about a sensor outage).
      decision_.reason = DecisionReason::kBlocked;
      decision_.detail = "nothing left to explore; probing waits for the bumper";
    }
  }
  status_.reason = decision_.reason;
  status_.detail = decision_.detail;
  status_.has_goal = decision_.hasGoal();
  if (status_.has_goal) {
    commitment_.commit(now_s);
    status_.goal_map = terrain_.map().cellCenter(decision_.goal);
    // Where the goal is and what it is worth, for a log or rviz reading the status: the
    // sequence of goals is what tells one mission from another.
    char worth[48] = "";
    if (decision_.reason == DecisionReason::kProbeEntropy) {
      std::snprintf(worth, sizeof(worth), "I_predict %.2f nat, ", decision_.value);
    } else if (decision_.reason == DecisionReason::kExplore && !decision_.passage &&
               mode_ != ExplorationMode::kFrontier) {
      std::snprintf(worth, sizeof(worth), "I_model %.3g, ", decision_.value);
    }
    char where[128];
    std::snprintf(where, sizeof(where), ": (%.2f, %.2f) m, %spath cost %.2f", status_.goal_map.x(),
                  status_.goal_map.y(), worth, decision_.cost);
    status_.detail += where;
    std::vector<Eigen::Vector2d> path;
    path.reserve(decision_.path.size());
    for (const CellIndex c : decision_.path) path.push_back(terrain_.map().cellCenter(c));
    follower_.setPath(std::move(path));
  } else {
    follower_.setPath({});
  }
  if (decision_.reason == DecisionReason::kFinished) status_.state = ExplorerState::kFinished;
  if (commitment_.everyGoalTried(decision_, now_s)) {
    status_.state = ExplorerState::kFinished;
    status_.detail = "every goal left was tried (" + decision_.detail + ")";
  }
}

bool Explorer::replanToGoal(const Eigen::Vector2d& robot_xy, double now_s) {
  CellIndex robot;
  if (terrain_.layersWithoutInformationGain().traversable.empty() ||
      !terrain_.map().tryToIndex(robot_xy, robot)) {
    return false;
  }
  const PlanResult plan = detail::planToGoal(
      strategyInputs(robot_xy, now_s, false), robot, decision_.goal,
      decision_.reason != DecisionReason::kExplore, params_.strategy.prediction_goal_clearance_m);
  if (plan.status != PlanStatus::kOk) return false;
  std::vector<Eigen::Vector2d> path;
  path.reserve(plan.cells.size());
  for (const CellIndex c : plan.cells) path.push_back(terrain_.map().cellCenter(c));
  follower_.setPath(std::move(path));
  decision_.path = plan.cells;
  decision_.cost = plan.cost;
  return true;
}

VelocityCommand Explorer::update(const Eigen::Isometry3d& T_map_base, double now_s) {
  if (!std::isfinite(now_s)) throw std::invalid_argument("Explorer: now_s is not finite");
  if (has_clock_ && now_s < last_now_s_) {
    // The clock went backwards (a simulation reset): plans and timers refer to another time.
    restartMission();
  }
  has_clock_ = true;
  last_now_s_ = now_s;
  status_.last_update_s = now_s;
  if (passive_) {
    if (now_s - last_passive_refresh_s_ >= params_.replan_period_s) {
      last_passive_refresh_s_ = now_s;
      terrain_.refresh();
      updateModelCounts();
    }
    has_force_ = false;
    return {};
  }
  if (status_.state != ExplorerState::kRunning || !finitePose(T_map_base) ||
      !health_.camera_alive) {
    // A dead camera freezes the map: walking on it would be walking blind, so stand still.
    if (held_since_s_ < 0.0) held_since_s_ = now_s;
    has_force_ = false;
    return {};
  }
  if (held_since_s_ >= 0.0) {
    holdTimers(now_s - held_since_s_);
    held_since_s_ = -1.0;
  }
  const Eigen::Vector2d robot_xy = T_map_base.translation().head<2>();
  if (started_) status_.path_length_m += (robot_xy - last_xy_).norm();
  last_xy_ = robot_xy;

  ReflexInputs reflex_in;
  reflex_in.now_s = now_s;
  reflex_in.travelled_m = status_.path_length_m;
  reflex_in.bumper_force_N = has_force_ && health_.bumper_alive
                                 ? latest_force_N_
                                 : std::numeric_limits<double>::quiet_NaN();
  // A dead bumper starts no push: there would be no force to stop it at a rigid obstacle.
  reflex_in.obstacle_distance_m = std::numeric_limits<double>::infinity();
  if (health_.bumper_alive && mode_ != ExplorationMode::kFrontier) {
    reflex_in.obstacle_distance_m = detail::apparentObstacleAhead(
        follower_.path(), robot_xy, params_.obstacle_lookahead_m,
        terrain_.layersWithoutInformationGain().geometric, terrain_.map());
    // A probe goal is the apparent obstacle the robot goes to touch: the push starts within
    // reach of it even where the latest map no longer shows it. A curtain the plate has nudged
    // swings away (its cells turn to floor), and the camera sees nothing closer than its
    // minimum range; without the push, the robot would reach the goal with no reading taken
    // and count the probe as done.
    const bool probe_goal = status_.has_goal && !status_.operator_goal && decision_.hasGoal() &&
                            decision_.reason != DecisionReason::kExplore;
    if (probe_goal) {
      reflex_in.obstacle_distance_m =
          std::min(reflex_in.obstacle_distance_m,
                   (terrain_.map().cellCenter(decision_.goal) - robot_xy).norm());
    }
  }
  has_force_ = false;
  const ReflexMode before = reflexes_.mode();
  const ReflexOutput reflex = reflexes_.update(reflex_in);
  if (reflex.mode == ReflexMode::kSampling && before != ReflexMode::kSampling) {
    ++status_.samplings;
    probe_sampled_ = decision_.hasGoal() && decision_.reason != DecisionReason::kExplore;
  }
  // A stalled push leads nowhere: the goal behind it is given up like an unreachable one.
  if (reflex.push_stalled && decision_.hasGoal()) strategy_.reportFailure(decision_.goal, now_s);
  status_.reflex = reflex.mode;

  const bool reflex_active = reflex.override_velocity;
  if (!started_) {
    started_ = true;
    start_xy_ = robot_xy;
    if (!status_.operator_goal) startLookAround(now_s, false);
  }
  if (status_.operator_goal) {
    if (reflex_active) return reflex.command;
    const bool replan =
        reflex.request_replan || now_s - last_decision_s_ >= params_.replan_period_s;
    return driveToOperatorGoal(Eigen::Vector3d(robot_xy.x(), robot_xy.y(), yawOf(T_map_base)),
                               replan, now_s);
  }
  if (look_around_.active() && !reflex_active) {
    const detail::LookAround::Step turn_step = look_around_.step(now_s);
    if (turn_step.turning) {
      status_.looking_around = true;
      VelocityCommand turn;
      turn.yaw_rate_rps = params_.look_around_rate_radps;
      return turn;
    }
    status_.looking_around = false;
    // The goal's surroundings have now been seen from it: do not pick it again at once, even if
    // cells the camera cannot see from there (under the robot, below its field of view) remain.
    if (turn_step.visited_goal) strategy_.reportVisited(*turn_step.visited_goal, now_s);
    last_decision_s_ = -1e18;
  }
  const bool due = redecide_ || now_s - last_decision_s_ >= params_.replan_period_s;
  // explore_lite plans at its planner frequency (replan_period_s here); a reached or missing
  // path waits for it rather than deciding at every control step.
  const bool path_done = follower_.done() && mode_ != ExplorationMode::kFrontier;
  if (!reflex_active && (due || reflex.request_replan || path_done)) {
    terrain_.refresh();
    last_decision_s_ = now_s;
    // explore_lite chooses afresh at every planning period (its progress timer lives in
    // FrontierStrategy::decide); Algorithm 2's goals are kept while worth it.
    // Keeping a goal reads I_model at the goal alone: the field waits for the next decision.
    const bool may_keep = mode_ != ExplorationMode::kFrontier && !redecide_ &&
                          !reflex.request_replan && !follower_.done();
    const bool probe_goal = decision_.hasGoal() && decision_.reason != DecisionReason::kExplore;
    bool worth_it = false;
    if (may_keep && decision_.hasGoal()) {
      const float goal_gain = decision_.reason == DecisionReason::kExplore
                                  ? terrain_.informationGainAt(decision_.goal)
                                  : 0.f;
      worth_it = detail::goalStillWorthIt(
          decision_, terrain_.layersWithoutInformationGain(), goal_gain,
          terrain_.predictor().learned(), health_.bumper_alive, params_.min_information_gain,
          params_.strategy.prediction_entropy_threshold_nat,
          params_.strategy.prediction_goal_clearance_m / terrain_.map().resolution());
    }
    if (probe_goal && ((reflex.request_replan && probe_sampled_) || follower_.done())) {
      // The probe is over: the reflex sampled and backed off, or the robot reached the goal
      // (pushed through, or found nothing there to push). Probing the same place again would
      // push the same front and measure the same cells, so it counts as tried for the mission
      // (eq. 25's apparent obstacles "probed without their entropy falling").
      strategy_.reportProbed(decision_.goal, now_s);
    }
    if (decision_.hasGoal() && decision_.passage &&
        detail::passageVisited(robot_xy, terrain_.map().cellCenter(decision_.goal),
                               params_.strategy.passage_reach_m, reflex.request_replan,
                               follower_.done())) {
      // The robot pushed into the passage or reached it: it is done, or the robot would walk
      // back and push through again.
      strategy_.reportVisited(decision_.goal, now_s);
    }
    const bool keep = may_keep && worth_it && commitment_.withinCommitment(now_s);
    redecide_ = false;
    if (!keep || !replanToGoal(robot_xy, now_s)) {
      if (keep) strategy_.reportFailure(decision_.goal, now_s);  // no longer reachable
      decide(robot_xy, now_s);
    }
  } else if (!reflex_active && status_.has_goal && mode_ != ExplorationMode::kFrontier) {
    const double distance = (status_.goal_map - robot_xy).norm();
    if (strategy_.reportProgress(distance, now_s)) {
      terrain_.refresh();
      decide(robot_xy, now_s);
    }
  }
  updateModelCounts();
  if (status_.state != ExplorerState::kRunning) return {};

  if (reflex_active) return reflex.command;
  const Eigen::Vector3d pose(robot_xy.x(), robot_xy.y(), yawOf(T_map_base));
  if (status_.has_goal) {
    const VelocityCommand cmd = follower_.compute(pose);
    if (follower_.status() == PathFollower::Status::kReached) {
      strategy_.reportReached();
      // explore_lite does not look around at a reached frontier (it faces it on arrival).
      if (decision_.reason == DecisionReason::kExplore && mode_ != ExplorationMode::kFrontier) {
        startLookAround(now_s, true);
        VelocityCommand turn;
        turn.yaw_rate_rps = params_.look_around_rate_radps;
        return turn;
      }
    }
    return cmd;
  }
  VelocityCommand look_around;
  if (decision_.reason == DecisionReason::kBlocked)
    look_around.yaw_rate_rps = params_.blocked_turn_rate_radps;
  return look_around;
}

}  // namespace haptic_exploration
