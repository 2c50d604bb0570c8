#pragma once
// What a mission report is made of, recorded while the Explorer runs: the time series of Fig.
// 11-12 and explored area vs time, and the explored floor per section measured against the
// world's ground truth. One recorder serves both drivers of the mission: the in-process
// MissionRunner (haptic_exploration_mission) and the explorer nodelet (escape_mission.launch
// report_dir:=), so both write the same report.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::evaluation {

/// One row of the time series (Fig. 11-12 and explored area vs time).
struct MissionSample {
  double sim_time_s = 0.0;
  double explored_area_m2 = 0.0;
  double observed_area_m2 = 0.0;
  std::string reason;
  std::string reflex;
  std::string detail;  ///< the latest decision's explanation
  std::size_t haptic_readings = 0;
  double path_length_m = 0.0;  ///< ExplorerStatus::path_length_m
  /// Explored floor per ground-truth section [m^2], in the world's section order (empty
  /// without ground truth): coverage vs time per section.
  std::vector<double> section_explored_m2;
  PredictionSummary predictions;
  std::vector<double> entropy_histogram;  ///< counts per bin over [kEntropyMin, kEntropyMax]
};

struct SectionResult {
  std::string name;
  double reachable_area_m2 = 0.0;
  double explored_area_m2 = 0.0;
  bool explored = false;
};

/// What the learned model says about one world object at the end (the outdoor check of
/// Section 5.3: passable grasses apart from trunk and rocks). Cells are the explorer's map
/// cells whose centre lies in the object's footprint (grown by one cell).
struct ObjectResult {
  std::string name;
  std::string kind;                     ///< "rigid", "cloth" or "stalks"
  double push_force_N = 0.0;            ///< the world's ground truth (NaN if not given)
  std::size_t predicted_cells = 0;      ///< apparent obstacles with a prediction (eq. 12)
  double mean_predicted_force_N = 0.0;  ///< over predicted_cells (NaN if none)
  double traversable_fraction = 0.0;    ///< of predicted_cells with mu_F <= F_trav
  double mean_entropy_nat = 0.0;        ///< over predicted_cells (NaN if none)
  std::size_t haptic_cells = 0;         ///< cells with haptic ground truth
  double mean_haptic_force_N = 0.0;     ///< over haptic_cells (NaN if none)
  /// Of MissionResult::unresolved_obstacle_cells, those within this object's footprint.
  std::size_t unresolved_cells = 0;
};

struct MissionResult {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  /// Why the mission ended (endReason() and the drivers):
  ///   "finished"             Algorithm 2's condition holds on every apparent obstacle: no
  ///                          explore goal left and I_predict <= I_thr everywhere
  ///                          (unresolved_obstacle_cells = 0); in the baseline, where nothing is
  ///                          predicted, nothing left to explore; in frontier mode, no frontier
  ///                          left (explore_lite's stop);
  ///   "finished_unprobeable" the strategy found no goal, but apparent-obstacle cells above
  ///                          I_thr (or, before the predictor learned, never touched) remain:
  ///                          every one was tried without its entropy falling, or is
  ///                          unreachable (unresolved_obstacle_cells > 0);
  ///   "all_goals_tried"      only blacklisted goals (explore goals given up on, frontiers
  ///                          without progress) were left for
  ///                          ExplorerParams::finish_when_only_blacklisted_s;
  ///   "max_sim_time"         the driver's time limit (the tool's --max-sim-time) came first;
  ///   "stopped"              the explorer was stopped (~stop service);
  ///   "shutdown"             the ROS node was shut down before the mission ended.
  std::string finished_reason;
  /// Apparent-obstacle cells with I_predict above I_thr at the end (see UnresolvedObstacles).
  std::size_t unresolved_obstacle_cells = 0;
  /// Their mean I_predict [nat]; NaN when there are none or none has a prediction.
  double unresolved_mean_entropy_nat = 0.0;
  /// Where they lie (with a world file as ground truth): the objects' shares are
  /// ObjectResult::unresolved_cells; these are the rest, on walls (thin rigid boxes, which
  /// `objects` leaves out) and outside every object's footprint (map artefacts: noise speckle,
  /// the rims of depressions, cells the camera saw only at grazing angles).
  std::size_t unresolved_on_walls = 0;
  std::size_t unresolved_elsewhere = 0;
  /// Of unresolved_elsewhere, those outside every section too (beyond the arena's walls, the
  /// meadow's fence): cells the robot cannot reach by construction.
  std::size_t unresolved_outside_sections = 0;
  /// false: no world file was the ground truth (a replay of recorded sensors): explored_area_m2
  /// is the whole observed floor, and reachable floor, sections and objects are not known.
  bool ground_truth = true;
  double explored_area_m2 = 0.0;
  double reachable_area_m2 = 0.0;
  double explored_fraction = 0.0;
  std::vector<SectionResult> sections;
  std::size_t haptic_samples = 0;  ///< bumper readings fused into the haptic model
  std::size_t haptic_cells = 0;
  std::size_t samplings = 0;  ///< sampling reflexes triggered
  std::size_t decisions = 0;
  double path_length_m = 0.0;  ///< distance the base travelled (ExplorerStatus::path_length_m)
  std::size_t camera_frames = 0;
  std::size_t bumper_readings = 0;
  std::vector<MissionSample> series;
  std::vector<ObjectResult> objects;  ///< one per world object that is not a wall
  std::string finished_detail;        ///< the last decision's explanation
};

constexpr double kEntropyMin = -1.5;  ///< [nat] histogram range of Fig. 12
constexpr double kEntropyMax = 1.5;
constexpr int kEntropyBins = 30;

struct MissionRecorderParams {
  double record_period_s = 1.0;  ///< time series resolution of the report [s of sim time]
  /// The time series keeps at most this many samples (0: no limit). When it is full, every
  /// other sample is dropped and the period doubles: a long mission keeps its whole history at
  /// a coarser resolution in bounded memory (~0.6 kB a sample). 2048 keeps an 1800 s mission at
  /// 1 s.
  std::size_t max_series_samples = 2048;
  /// A section counts as explored when this fraction of its reachable floor was observed.
  double section_explored_fraction = 0.5;
  std::string validate() const;
};

/// The apparent obstacles Algorithm 2 still has a question about at the explorer's state.
struct UnresolvedObstacles {
  /// p_geom = 0 cells, no depression, without haptic ground truth, whose I_predict (eq. 13)
  /// exceeds I_thr; before the predictor is learned, every such cell (eq. 26 would touch it).
  /// 0 when the mode does not learn (baseline, frontier): nothing is predicted there.
  std::size_t cells = 0;
  /// Mean I_predict of those cells with a prediction [nat]; NaN if none has one.
  double mean_entropy_nat = 0.0;
};
UnresolvedObstacles unresolvedObstacles(const Explorer& explorer);
/// Whether cell i of the explorer's layers is one of unresolvedObstacles()'s cells.
bool isUnresolvedObstacle(const Explorer& explorer, std::size_t i);

/// The Explorer's end state as a report's finished_reason (see MissionResult): "finished" or
/// "finished_unprobeable" when the last decision was kFinished (by unresolvedObstacles().cells
/// being 0 or not), "all_goals_tried" when the explorer finished with only blacklisted goals
/// left, "stopped", or "" while it still runs (or is paused).
std::string endReason(const Explorer& explorer);

class MissionRecorder {
 public:
  /// @param world ground truth: sections and their reachable floor
  /// @param T_world_map pose of the explorer's map frame in the world (the simulator's odom
  ///        frame, i.e. the robot's start pose: startPose(world))
  /// @throw std::invalid_argument naming a bad parameter.
  MissionRecorder(world::WorldDescription world, const Eigen::Isometry3d& T_world_map,
                  MissionRecorderParams params = {});

  /// Without ground truth (a replay of recorded sensors, no world file): the explored area is
  /// every observed cell; no sections, reachable floor or objects (MissionResult::ground_truth).
  /// @throw std::invalid_argument naming a bad parameter.
  static MissionRecorder withoutGroundTruth(MissionRecorderParams params = {});

  /// The robot's start pose in the world, where the simulator puts its odom (= map) frame.
  static Eigen::Isometry3d startPose(const world::WorldDescription& world);

  /// Appends a sample of `explorer` at `sim_time_s` on the record grid (t = 0, 1, 2, ... x
  /// recordPeriod(); the first call always records). Returns the appended sample or nullptr.
  const MissionSample* record(const Explorer& explorer, double sim_time_s);

  /// The result at the end: a last sample, explored areas per section, the explorer's counts.
  /// camera_frames and bumper_readings are the caller's (set them on the result).
  MissionResult finish(const Explorer& explorer, double sim_time_s, const std::string& reason,
                       double wall_time_s) const;

  /// Forgets the time series (a mission that starts over); the period is record_period_s again.
  void reset();
  /// The current period of the time series: record_period_s, doubled each time the series
  /// reached max_series_samples.
  double recordPeriod() const { return period_s_; }

  const world::WorldDescription& world() const { return world_; }
  const std::vector<MissionSample>& series() const { return series_; }

  bool hasGroundTruth() const { return ground_truth_; }

  /// Fills sections, explored_area_m2, reachable_area_m2 and explored_fraction of `result`
  /// from the explorer's map: a cell counts when its centre lies in a section and outside every
  /// rigid obstacle's footprint (without ground truth: every observed cell counts).
  void exploredAreas(const Explorer& explorer, MissionResult& result) const;
  /// Fills objects of `result` from the explorer's layers (see ObjectResult).
  void objectPredictions(const Explorer& explorer, MissionResult& result) const;

 private:
  MissionSample sample(const Explorer& explorer, double sim_time_s) const;
  /// The section of map cell `c` whose floor counts as explored (-1: none, or under a rigid
  /// footprint), from a cache: the world is static, so each cell is classified once.
  int cellSection(const ElevationMap& map, CellIndex c) const;

  world::WorldDescription world_;
  bool ground_truth_ = true;
  Eigen::Isometry3d T_world_map_;
  MissionRecorderParams params_;
  std::vector<double> section_reachable_m2_;
  std::vector<MissionSample> series_;
  double next_record_s_ = 0.0;
  double period_s_ = 1.0;  // record_period_s x 2^(times the series was halved)
  // cellSection()'s cache: section + 2 per cell (0 = not classified yet), over a window that
  // grows with the map; valid for the map geometry (cell size, centre of cell 0) it was made for.
  mutable GridLayer<std::int16_t> section_cache_;
  mutable double cache_resolution_m_ = 0.0;
  mutable Eigen::Vector2d cache_cell0_m_ = Eigen::Vector2d::Zero();
};

}  // namespace haptic_exploration::evaluation
