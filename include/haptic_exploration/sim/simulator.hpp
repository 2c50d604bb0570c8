#pragma once
// The Bullet hexapod world: the robot of Section 5.1 (Fig. 5) with its haptic bumper, in a world
// loaded from worlds/*.yaml (rigid walls and boxes, cloth curtains, compliant stalks).
// Headless, deterministic for a seed, as fast as the CPU allows or locked to a real-time factor.
// Bullet stays behind the pimpl: including this header pulls in Eigen only.
//
// Frames (REP-103/105): world (z up, floor z = 0); odom = the base pose at start (T265 style);
// base_link = trunk centre, x forward, y left, z up; bumper = front face centre of the bumper
// plate, x forward, y left; camera optical = REP-103 (z forward, x right, y down).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/robot/robot_description.hpp"
#include "haptic_exploration/sim/scene_mesh.hpp"
#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::sim {

/// How the robot body is simulated.
enum class RobotModel {
  /// A dynamic trunk box driven towards the commanded velocity by a horizontal force bounded by
  /// the traction limit mu * m * g (so whether it pushes through an obstacle is decided by
  /// physics); the legs only appear in the scene meshes, animated by a tripod gait.
  kFast,
  /// A floating-base btMultiBody with 18 motorised joints (coxa yaw, femur and tibia pitch per
  /// leg, position motors limited to the AX-12 stall torque) walking a tripod gait by inverse
  /// kinematics on feet with Coulomb friction: slower to simulate, but the legs are real.
  kMultibody,
};

/// "fast" or "multibody" (as in a ROS parameter `robot_model`); anything else throws
/// std::invalid_argument naming the value.
RobotModel robotModelFromString(const std::string& name);

struct SimulatorParams {
  // ---- time ----
  /// Physics step [s]. The cloth forces depend on it; the calibration (tests, docs) is at 1/300 s.
  double physics_step_s = 1.0 / 300.0;
  double bumper_rate_Hz = 300.0;    ///< bumper servo torque sampling rate (paper: 300 Hz)
  double odometry_rate_Hz = 200.0;  ///< T265 pose rate
  double real_time_factor = 0.0;    ///< 0 = as fast as possible; else sim s per wall s
  std::uint32_t seed = 1;           ///< seeds every random source (sensor noise, stalks)
  RobotModel robot_model = RobotModel::kFast;

  // ---- sensors ----
  double bumper_torque_noise_Nm = 0.005;  ///< std dev of the Gaussian torque reading noise
  double odom_scale_drift = 0.0;          ///< relative error of odometry translation (0.01 = 1 %)
  double odom_yaw_drift_rad_per_m = 0.0;  ///< yaw error accumulated per metre travelled
  double odom_noise_m = 0.0;              ///< std dev of per-sample translation random walk [m]

  // ---- robot (paper: fits a 40 cm square, ~2 kg) ----
  double robot_mass_kg = 2.0;  ///< trunk + legs (multibody: half in the legs)
  /// Traction coefficient mu. Fast model: the legs push at most mu * m * g horizontally (14.4 N
  /// with the plate, what the bumper reads against the rigid outdoor obstacles of Table 5).
  /// Multibody model: the Coulomb coefficient between feet and ground.
  double traction_coefficient = 0.7;
  /// Fast model: time constant of the gait's velocity tracking (critically damped, natural
  /// frequency 2 / tau). It also sets the legs' compliance: a stalled robot stores at most
  /// traction / (m (2 / tau)^2) = 1.1 cm of tracking error, released at once when it backs off.
  double velocity_time_constant_s = 0.08;
  double max_speed_mps = 0.3;       ///< commands are clamped to this speed
  double max_yaw_rate_radps = 1.0;  ///< and this yaw rate
  double gait_cycle_s = 0.8;        ///< tripod gait period (fast model: leg animation)

  // ---- haptic bumper (parallelogram hinge approximated by one slider, see simulator_impl.hpp) --
  double bumper_kp_Nm_per_rad = 25.0;       ///< servo position gain (explicit PD torque)
  double bumper_kd_Nms_per_rad = 0.15;      ///< servo damping
  double bumper_torque_limit_Nm = 3.0;      ///< servo torque limit (XM430 current limit)
  double bumper_max_deflection_deg = 25.0;  ///< mechanical stop of the hinge

  /// The mounts (camera, bumper plate, arm length, trunk height) as the real robot's stack
  /// publishes them: config/robot.yaml, read by this struct's owner (the hexapod_sim node's
  /// ~robot, haptic_exploration_mission's --config), so it is not in the field list below.
  /// The simulated plate faces forward: bumper_mount's angles must be 0.
  RobotDescription robot;

  bool include_robot_in_scene = false;  ///< collectSceneMeshes also emits trunk/legs/bumper

  /// Empty when valid, else a message naming the first bad field.
  std::string validate() const;
};

/// The config keys of SimulatorParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, SimulatorParams& p) {
  v("physics_step_s", p.physics_step_s);
  v("bumper_rate_Hz", p.bumper_rate_Hz);
  v("odometry_rate_Hz", p.odometry_rate_Hz);
  v("real_time_factor", p.real_time_factor);
  v("seed", p.seed);
  v.enumeration("robot_model", p.robot_model,
                {{"fast", RobotModel::kFast}, {"multibody", RobotModel::kMultibody}});
  v("bumper_torque_noise_Nm", p.bumper_torque_noise_Nm);
  v("odom_scale_drift", p.odom_scale_drift);
  v("odom_yaw_drift_rad_per_m", p.odom_yaw_drift_rad_per_m);
  v("odom_noise_m", p.odom_noise_m);
  v("robot_mass_kg", p.robot_mass_kg);
  v("traction_coefficient", p.traction_coefficient);
  v("velocity_time_constant_s", p.velocity_time_constant_s);
  v("max_speed_mps", p.max_speed_mps);
  v("max_yaw_rate_radps", p.max_yaw_rate_radps);
  v("gait_cycle_s", p.gait_cycle_s);
  v("bumper_kp_Nm_per_rad", p.bumper_kp_Nm_per_rad);
  v("bumper_kd_Nms_per_rad", p.bumper_kd_Nms_per_rad);
  v("bumper_torque_limit_Nm", p.bumper_torque_limit_Nm);
  v("bumper_max_deflection_deg", p.bumper_max_deflection_deg);
  v("include_robot_in_scene", p.include_robot_in_scene);
}

/// Commanded body velocity in base_link (what /cmd_vel carries).
struct BaseVelocity {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

/// One bumper servo reading (what /bumper/joint_states carries as effort).
struct BumperSample {
  double stamp_s = 0.0;    ///< sim time
  double torque_Nm = 0.0;  ///< servo torque holding the plate, + noise; > 0 when pushed back
  /// bumper_link at the sample as the stack sees it: odometry * the plate's preset mount.
  Eigen::Isometry3d T_odom_bumper = Eigen::Isometry3d::Identity();
};

/// One odometry reading (T265 style).
struct OdometrySample {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity_base_mps = Eigen::Vector3d::Zero();  ///< in base_link
  double yaw_rate_rps = 0.0;
};

class Simulator {
 public:
  /// Builds the Bullet world. Throws std::invalid_argument when params.validate() fails or the
  /// world is unusable (e.g. an object with non-positive size).
  explicit Simulator(const world::WorldDescription& world, SimulatorParams params = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Sets the body velocity command (held until the next call). Non-finite values throw
  /// std::invalid_argument; magnitudes beyond max_speed_mps / max_yaw_rate_radps are clamped.
  void setCommand(const BaseVelocity& command);
  const BaseVelocity& command() const;

  /// Steps physics by duration_s (rounded to whole steps), queues bumper samples at
  /// bumper_rate_Hz and odometry at odometry_rate_Hz. With real_time_factor > 0, sleeps to keep
  /// sim time / wall time at that factor. Throws std::invalid_argument if duration_s < 0.
  void advance(double duration_s);
  double time() const;  ///< sim time [s]

  /// Samples queued since the last call, oldest first. Each queue keeps the newest
  /// kMaxQueuedSamples: a caller that never takes one kind (the headless mission reads the
  /// odometry pose from T_odom_base()) or falls far behind loses the oldest, counted by
  /// droppedSamples(), instead of the queue growing by 34 kB a second of sim time.
  std::vector<BumperSample> takeBumperSamples();
  std::vector<OdometrySample> takeOdometrySamples();
  /// 6.8 s of bumper samples at 300 Hz, 10 s of odometry at 200 Hz.
  static constexpr std::size_t kMaxQueuedSamples = 2048;
  /// Samples of both kinds dropped from full queues since construction.
  std::size_t droppedSamples() const;

  Eigen::Isometry3d T_world_base() const;  ///< ground truth
  Eigen::Isometry3d T_world_odom() const;  ///< ground truth: the start pose of base_link
  /// Latest odometry sample (updated at odometry_rate_Hz), with the configured drift.
  Eigen::Isometry3d T_odom_base() const;
  Eigen::Isometry3d T_base_camera_optical() const;  ///< fixed mount
  /// Current pose of the bumper plate front face (deflects with the hinge).
  Eigen::Isometry3d T_base_bumper() const;
  /// Ground-truth camera pose in the world (T_world_base * T_base_camera_optical).
  Eigen::Isometry3d cameraPose() const;

  /// Servo torque now [N m], without noise (for tests). > 0 when the plate is pushed back.
  double bumperTorqueNow() const;
  /// Hinge deflection from the preset position [rad], > 0 pushed back.
  double bumperDeflectionRad() const;
  /// Ground-truth velocity of base_link in the world [m/s].
  Eigen::Vector3d baseVelocityWorld() const;

  /// Appends the scene's triangles in the world frame: ground, rigid objects (boxes, cylinders),
  /// each cloth as its current deformed mesh, every stalk as a thin box along its segments; the
  /// robot only if include_robot_in_scene.
  void collectSceneMeshes(std::vector<ColoredMesh>& out) const;

  const world::WorldDescription& world() const;
  const SimulatorParams& params() const;

  /// Largest displacement of a node of the named cloth from its rest position [m] (diagnostics
  /// for tests). Throws std::invalid_argument if no cloth has that name.
  double clothMaxDisplacement_m(const std::string& name) const;
  /// True while the named cloth sleeps (settled and clear of the robot: Bullet skips it).
  /// Throws std::invalid_argument if no cloth has that name.
  bool clothAsleep(const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptic_exploration::sim
