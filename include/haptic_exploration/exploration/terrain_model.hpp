#pragma once
// The traversability model of Fig. 2: the exteroceptive map (ElevationMap, p_geom of eq. 5), the
// haptic model (HapticMap, eq. 9) and the learned predictor (ForcePredictor, eq. 11-13) fused by
// eq. (4) into the dense layers the planner and the exploration strategy read.
//
// Why dense layers: A*, the distance transform and the information gain sweep whole regions, and
// a bounded window over the observed part of the map (plus a margin of unknown cells, which
// eq. 8 counts as targets) is a few tens of thousands of cells for the paper's 35 m^2 arena.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/information_gain.hpp"
#include "haptic_exploration/haptic/haptic_map.hpp"
#include "haptic_exploration/learning/appearance_descriptor.hpp"
#include "haptic_exploration/learning/force_predictor.hpp"
#include "haptic_exploration/learning/training_set.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "haptic_exploration/map/obstacle_distance.hpp"

namespace haptic_exploration {

struct TerrainModelParams {
  ElevationMapParams map{};
  GeometricTraversabilityParams geometry{};
  ObstacleDistanceParams distance{};
  HapticMapParams haptic{};
  ForcePredictorParams predictor{};
  HistogramDescriptorParams histogram{};
  InformationGainParams information_gain{};
  /// false = the paper's baseline: nothing is learned and every apparent obstacle without haptic
  /// ground truth stays untraversable.
  bool learning_enabled = true;
  /// Fused forces above this are learned as this value [N]: the training-force clamp of
  /// TrainingSet (see kDefaultMaxTrainingForceN for why 6.34 N). The haptic map (eq. 2) keeps
  /// the real fused force.
  double max_training_force_N = kDefaultMaxTrainingForceN;
  /// A bumper reading above F_trav is not fused into the front-edge cells whose appearance the
  /// predictor surely knows to be passable (mu_F <= F_trav with I_predict <= I_thr), unless the
  /// whole edge is: the stall comes from the rest of the edge. One force sensor cannot tell
  /// which part of its 0.30 m edge pushes back, and a plate pressed against a door post beside a
  /// curtain would otherwise teach the curtain's appearance as rigid. The readings at or below
  /// F_trav still go to every cell, and so does every reading before anything is learned.
  /// false: eq. (9) over the whole edge for every reading, as the haptic module alone does.
  bool spare_known_passable_from_stalls = true;
  /// Unknown cells kept around the observed bounding box in the dense layers [m]. eq. (8) counts
  /// unknown cells within delta_sensor as targets, so this must be >= sensor_range_m to see the
  /// information behind the map border.
  double window_margin_m = 2.2;
  /// Empty if valid, else a message naming the first bad field (with its sub-struct prefix).
  std::string validate() const;
};

/// The config keys of TerrainModelParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, TerrainModelParams& p) {
  visitNamespace(v, "map", p.map);
  visitNamespace(v, "geometry", p.geometry);
  visitNamespace(v, "distance", p.distance);
  visitNamespace(v, "haptic", p.haptic);
  visitNamespace(v, "predictor", p.predictor);
  visitNamespace(v, "histogram", p.histogram);
  visitNamespace(v, "information_gain", p.information_gain);
  v("learning_enabled", p.learning_enabled);
  v("max_training_force_N", p.max_training_force_N);
  v("spare_known_passable_from_stalls", p.spare_known_passable_from_stalls);
  v("window_margin_m", p.window_margin_m);
}

/// Every layer the planner, the strategy and the figures use, all over one window.
struct TerrainLayers {
  double resolution_m = 0.05;
  GridLayer<float> elevation;        ///< fused height [m], NaN = unobserved
  GridLayer<Rgb8> color;             ///< top-surface colour (black where unobserved)
  GridLayer<std::int8_t> geometric;  ///< p_geom: -1 unknown, 0 apparent obstacle, 1 free (eq. 5)
  /// 1 = a p_geom = 0 cell that is a depression, not an obstacle: the body of its step (the
  /// tallest cell of its 3x3 neighbourhood) rises less than half of t_trav above the lowest
  /// `ground` cell of its 5x5 neighbourhood, as at a hole or a drop-off. Nothing there can be
  /// pushed, so it stays untraversable and is neither learned nor predicted nor probed
  /// (depressionLayer).
  GridLayer<std::uint8_t> depression;
  /// 1 = ground: a free cell of a free region at least the robot's footprint (groundLayer); a
  /// free cell on an obstacle's flat top is 0. Exploration goals lie on ground.
  GridLayer<std::uint8_t> ground;
  GridLayer<std::uint8_t> traversable;   ///< p_hat of eq. (4): 1 passable, 0 not
  GridLayer<float> haptic_force;         ///< fused force F_k [N] of haptic cells, NaN elsewhere
  GridLayer<float> predicted_force;      ///< mu_F [N] of apparent obstacles, NaN elsewhere
  GridLayer<float> predicted_variance;   ///< sigma_F^2 of apparent obstacles, NaN elsewhere
  GridLayer<float> predicted_entropy;    ///< I_predict [nat] (eq. 13) of apparent obstacles
                                         ///< without haptic truth, NaN elsewhere
  GridLayer<float> obstacle_distance_m;  ///< to the closest p_hat = 0 cell
  GridLayer<std::uint8_t> too_close;     ///< within the robot radius of a p_hat = 0 cell
  GridLayer<float> penalty;              ///< c_d of eq. (20)
  GridLayer<float> information_gain;     ///< I_model of eq. (8) for p_hat = 1 cells (see
                                         ///< TerrainModel::layersWithoutInformationGain)
};

/// Counts of the predictions over the apparent obstacles, as in Fig. 11.
struct PredictionSummary {
  std::size_t obstacle_cells = 0;    ///< p_geom = 0 cells without haptic ground truth
  std::size_t haptic_cells = 0;      ///< cells with haptic ground truth
  std::size_t training_samples = 0;  ///< training cells (eq. 11; ForcePredictor::trainingSize)
  std::size_t sure = 0;              ///< entropy below I_thr
  std::size_t unsure = 0;
  std::size_t traversable = 0;  ///< mu_F <= F_trav
  std::size_t untraversable = 0;
};

class TerrainModel {
 public:
  /// @throw std::invalid_argument naming the bad field.
  explicit TerrainModel(TerrainModelParams params = {});

  /// Fuses a coloured cloud into the elevation map (and its carving octree).
  /// @throw std::invalid_argument on a non-finite pose or stamp (see ElevationMap::integrate).
  IntegrationStats addCloud(const Eigen::Isometry3d& T_map_sensor,
                            const ColoredPointCloud& cloud_sensor, double stamp_s);

  /// Fuses one calibrated bumper force into the cells under the bumper's front edge (eq. 9), a
  /// stall not into the edge's cells known passable (spare_known_passable_from_stalls).
  /// Returns the number of cells updated. @throw std::invalid_argument on NaN pose or force.
  std::size_t addBumperForce(const Eigen::Isometry3d& T_map_bumper, double force_N, double stamp_s);

  /// Recomputes the dense layers: p_geom, the predictor's obstacle set and training set, eq. (4),
  /// obstacle distance and penalty, and the information gain. Cheap when nothing changed. The
  /// information gain, the dearest layer, is computed when first read: by layers() (or
  /// informationGainAt() for one cell), incrementally from the last field it computed.
  /// Cells within `cleared_radius_m` of `cleared_center` are reported traversable (Sec. 4.5:
  /// the area around a prediction goal is temporarily cleared so the robot can approach it);
  /// pass a radius of 0 for none.
  void refresh(const Eigen::Vector2d& cleared_center = Eigen::Vector2d::Zero(),
               double cleared_radius_m = 0.0);

  /// Every layer of the last refresh(), I_model included: the first call after a refresh() that
  /// changed the layers computes the information gain (InformationGainField::refresh). Like the
  /// rest of the class, not to be called from two threads at once.
  const TerrainLayers& layers() const;
  /// The layers of the last refresh() without computing what is pending: `information_gain` is
  /// either the complete field or empty (pending, or disabled). For callers that do not read it.
  const TerrainLayers& layersWithoutInformationGain() const { return layers_; }
  /// I_model (eq. 8) at cell `c`, as layers().information_gain holds it (0 outside the window
  /// or with the information gain disabled); while the field is pending, one cell's ray tree.
  float informationGainAt(CellIndex c) const;
  PredictionSummary predictionSummary() const;
  /// Entropies of every apparent-obstacle prediction (for Fig. 12).
  std::vector<float> predictionEntropies() const;

  /// Read-only: the map changes through addCloud(), loadState() and reset(), which keep the
  /// layers, the haptic cells and the training set consistent with it.
  const ElevationMap& map() const { return map_; }
  const HapticMap& haptics() const { return haptics_; }
  const ForcePredictor& predictor() const { return predictor_; }
  const TerrainModelParams& params() const { return params_; }
  /// Changes t_trav (eq. 5-6), F_trav (eq. 2 for p_haptic and p_predict) and I_thr at run time
  /// (dynamic_reconfigure). The map, the haptic cells and the training set stay; p_geom, the
  /// obstacle set, p_predict and eq. (4) are recomputed from the new values at the next
  /// refresh(). @throw std::invalid_argument naming the field (nothing changed) if the values
  /// fail TerrainModelParams::validate() (e.g. F_trav not below max_training_force_N).
  void setThresholds(double step_height_m, double traversable_force_N,
                     double entropy_threshold_nat);

  /// Saves what a restarted stack needs to resume: the elevation map to `path` (ElevationMap's
  /// binary format, so the elevation_mapper's load_map reads it too) and the haptic cells (eq. 9
  /// state) with the GP training set (cell, snapped descriptor, target, in GP order) to
  /// hapticStatePath(path) as full-precision text, which also names the map it belongs to by
  /// size and CRC-32. Atomic as a whole: the map is written to `path` + ".new" first, the haptic
  /// file's atomic rename commits the save, then the map is renamed over `path`; after a kill -9
  /// at any instant loadState() reads the complete old state or the complete new one. The next
  /// save finishes or removes what a killed one left (".new", ".partial" files).
  /// Saves of the same path must not run concurrently.
  /// @throw std::runtime_error naming the file and the failing step.
  void saveState(const std::string& path) const;
  /// Replaces the map, the haptic cells and the training set by those saveState() wrote; the
  /// GP is rebuilt from the saved samples in their order (the same predictions), the obstacle
  /// set and the layers at the next refresh(). Reads the map file the haptic file names
  /// (`path`, or `path` + ".new" after a save killed between its renames); files of the earlier
  /// format (no map identity) still load. On any problem (missing or truncated file, wrong
  /// format, other cell size or descriptor, a training sample without a haptic cell, a map
  /// other than the one the haptic file names or, in the earlier format, one without an
  /// observed map cell around a training sample, i.e. files of two different saves) throws
  /// std::runtime_error naming the files and what is wrong, leaving this model untouched.
  void loadState(const std::string& path);
  /// The file next to `path` that holds the haptic cells and the training set.
  static std::string hapticStatePath(const std::string& path) { return path + ".haptic"; }

  /// Observed area of the elevation map [m^2].
  double observedAreaM2() const;
  /// Forgets everything (map, haptics, predictor, layers).
  void reset();
  /// Whether refresh() computes I_model (eq. 8, the dearest layer); on by default. Off (the
  /// frontier mode, which has no use for it) leaves layers().information_gain empty.
  void setInformationGainEnabled(bool enabled);
  /// The camera's height above the floor for the information gain's line of sight (eq. 8), e.g.
  /// from the robot's tf once it is known; the next refresh() recomputes the field.
  /// @throw std::invalid_argument unless finite and > 0 (nothing changed).
  void setCameraHeight(double camera_height_m);

 private:
  TrainingMapView trainingView() const;
  void updatePredictor();
  void fuseLayers(const Eigen::Vector2d& cleared_center, double cleared_radius_m);
  // An appearance the predictor surely predicts passable.
  bool knownPassable(CellIndex cell) const;

  TerrainModelParams params_;
  ElevationMap map_;
  HapticMap haptics_;
  ForcePredictor predictor_;
  // The information gain is filled in on first read (layers(), informationGainAt()): these
  // three change in const methods.
  mutable InformationGainField information_gain_;
  TrainingSet training_;  // eq. (11): which haptic cells train, with which descriptor and target
  mutable TerrainLayers layers_;
  std::vector<CellIndex> stall_cells_;  // addBumperForce's edge cells that take a stall (reused)
  mutable bool gain_pending_ = false;   // layers_.information_gain is empty, to be computed
  bool map_changed_ = true;
  bool haptics_changed_ = true;
  bool thresholds_changed_ = false;  // eq. (4) must be re-fused with new F_trav / I_thr
  bool information_gain_enabled_ = true;
  Eigen::Vector2d last_cleared_center_ = Eigen::Vector2d::Zero();
  double last_cleared_radius_m_ = 0.0;
};

}  // namespace haptic_exploration
