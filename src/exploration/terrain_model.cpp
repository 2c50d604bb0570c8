#include "haptic_exploration/exploration/terrain_model.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <vector>

#include "haptic_exploration/common/atomic_file.hpp"
#include "haptic_exploration/learning/traversability.hpp"

namespace haptic_exploration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.empty() ? std::string() : prefix + "." + message;
}

}  // namespace

std::string TerrainModelParams::validate() const {
  for (const std::string& m :
       {prefixed("map", map.validate()), prefixed("geometry", geometry.validate()),
        prefixed("distance", distance.validate()), prefixed("haptic", haptic.validate()),
        prefixed("predictor", predictor.validate()), prefixed("histogram", histogram.validate()),
        prefixed("information_gain", information_gain.validate())}) {
    if (!m.empty()) return m;
  }
  if (std::abs(haptic.cell_size_m - map.cell_size_m) > 1e-12) {
    return "haptic.cell_size_m must equal map.cell_size_m";
  }
  if (std::abs(information_gain.resolution_m - map.cell_size_m) > 1e-12) {
    return "information_gain.resolution_m must equal map.cell_size_m";
  }
  if (std::abs(histogram.cell_size_m - map.cell_size_m) > 1e-12) {
    return "histogram.cell_size_m must equal map.cell_size_m";
  }
  if (std::abs(haptic.traversable_force_N - predictor.traversable_force_N) > 1e-12) {
    return "haptic.traversable_force_N must equal predictor.traversable_force_N (F_trav)";
  }
  if (!(max_training_force_N > predictor.traversable_force_N) ||
      !std::isfinite(max_training_force_N)) {
    return "max_training_force_N must be finite and above predictor.traversable_force_N";
  }
  if (!(window_margin_m >= 0.0) || !std::isfinite(window_margin_m)) {
    return "window_margin_m must be finite and >= 0";
  }
  return {};
}

TerrainModel::TerrainModel(TerrainModelParams params)
    : params_([&] {
        if (const std::string m = params.validate(); !m.empty()) {
          throw std::invalid_argument("TerrainModelParams: " + m);
        }
        return params;
      }()),
      map_(params_.map),
      haptics_(params_.haptic),
      predictor_(params_.predictor),
      information_gain_(params_.information_gain),
      training_(TrainingSetParams{params_.predictor.descriptor, params_.histogram,
                                  params_.max_training_force_N}) {
  layers_.resolution_m = params_.map.cell_size_m;
}

IntegrationStats TerrainModel::addCloud(const Eigen::Isometry3d& T_map_sensor,
                                        const ColoredPointCloud& cloud_sensor, double stamp_s) {
  const IntegrationStats stats = map_.integrate(T_map_sensor, cloud_sensor, stamp_s);
  map_changed_ = map_changed_ || stats.changed();
  return stats;
}

std::size_t TerrainModel::addBumperForce(const Eigen::Isometry3d& T_map_bumper, double force_N,
                                         double stamp_s) {
  if (params_.spare_known_passable_from_stalls && force_N > haptics_.params().traversable_force_N &&
      predictor_.learned()) {
    const std::vector<CellIndex> edge = haptics_.bumperCells(T_map_bumper);
    stall_cells_.clear();
    for (const CellIndex c : edge) {
      if (!knownPassable(c)) stall_cells_.push_back(c);
    }
    if (!stall_cells_.empty() && stall_cells_.size() < edge.size()) {
      // addCellReading checks the force and the stamp before it fuses anything.
      for (const CellIndex c : stall_cells_) haptics_.addCellReading(c, force_N, stamp_s);
      haptics_changed_ = true;
      return stall_cells_.size();
    }
  }
  const std::size_t cells = haptics_.addReading(T_map_bumper, force_N, stamp_s);
  haptics_changed_ = haptics_changed_ || cells > 0;
  return cells;
}

bool TerrainModel::knownPassable(CellIndex cell) const {
  const std::optional<ForcePrediction> p = predictor_.appearancePrediction(cell);
  return p && p->traversable && p->entropy_nat <= predictor_.params().entropy_threshold_nat;
}

TrainingMapView TerrainModel::trainingView() const {
  return TrainingMapView{layers_.elevation, layers_.color, layers_.geometric, layers_.depression};
}

void TerrainModel::refresh(const Eigen::Vector2d& cleared_center, double cleared_radius_m) {
  if (map_changed_) {
    CellIndex min, max;
    if (map_.bounds(min, max)) {
      const int margin = static_cast<int>(std::ceil(params_.window_margin_m / map_.resolution()));
      min = {min.x - margin, min.y - margin};
      max = {max.x + margin, max.y + margin};
      layers_.elevation = map_.elevationLayer(min, max);
      layers_.color = map_.colorLayer(min, max);
      layers_.geometric = geometricTraversability(map_, min, max, params_.geometry);
      layers_.ground = groundLayer(layers_.geometric);
      layers_.depression = depressionLayer(layers_.elevation, layers_.geometric, layers_.ground,
                                           params_.geometry.max_step_height_m);
    } else {
      layers_ = TerrainLayers{};
      layers_.resolution_m = map_.resolution();
      gain_pending_ = false;
    }
  }
  if (params_.learning_enabled && (map_changed_ || haptics_changed_)) updatePredictor();
  // The fused layers depend only on the map, the haptics, the predictor (which follows those
  // two) and the cleared disc: with none of them changed, the last result still holds.
  const bool same_disc = cleared_radius_m == last_cleared_radius_m_ &&
                         (cleared_radius_m <= 0.0 || cleared_center == last_cleared_center_);
  if (map_changed_ || haptics_changed_ || thresholds_changed_ || !same_disc ||
      layers_.traversable.empty()) {
    fuseLayers(cleared_center, cleared_radius_m);
    last_cleared_center_ = cleared_center;
    last_cleared_radius_m_ = cleared_radius_m;
  }
  map_changed_ = false;
  haptics_changed_ = false;
  thresholds_changed_ = false;
}

void TerrainModel::updatePredictor() {
  // eq. (11)-(13) as TrainingSet decides them (the force_learner node runs the same step on the
  // tiles it receives). Every haptic cell is offered: one that became an apparent obstacle only
  // now (its neighbour seen later) trains now, a learnt one only when its target changed.
  std::vector<HapticSample> cells;
  cells.reserve(haptics_.size());
  haptics_.forEachCell([&](CellIndex c, const HapticCell& h) {
    cells.push_back(HapticSample{c, h.force_N});
  });
  training_.update(trainingView(), cells, predictor_);
}

void TerrainModel::fuseLayers(const Eigen::Vector2d& cleared_center, double cleared_radius_m) {
  const GridLayer<std::int8_t>& geometric = layers_.geometric;
  const CellIndex origin = geometric.origin();
  const int w = geometric.width();
  const int h = geometric.height();
  layers_.traversable = GridLayer<std::uint8_t>(origin, w, h, 1);
  layers_.haptic_force = GridLayer<float>(origin, w, h, kNaN);
  layers_.predicted_force = GridLayer<float>(origin, w, h, kNaN);
  layers_.predicted_variance = GridLayer<float>(origin, w, h, kNaN);
  layers_.predicted_entropy = GridLayer<float>(origin, w, h, kNaN);
  if (geometric.empty()) {
    layers_.obstacle_distance_m = {};
    layers_.too_close = {};
    layers_.penalty = {};
    layers_.information_gain = {};
    gain_pending_ = false;
    return;
  }
  const bool learned = params_.learning_enabled && predictor_.learned();
  const double res = map_.resolution();
  const double cleared_r2 = cleared_radius_m * cleared_radius_m;
  GridLayer<std::int8_t> distance_input(origin, w, h, kGeomUnknown);
  for (std::size_t i = 0; i < geometric.size(); ++i) {
    const CellIndex c = geometric.cellAt(i);
    const std::int8_t p_geom = geometric.data()[i];
    const HapticCell* haptic = haptics_.find(c);
    std::optional<bool> p_haptic;
    if (haptic != nullptr) {
      p_haptic = haptic->force_N <= params_.haptic.traversable_force_N;
      layers_.haptic_force.data()[i] = static_cast<float>(haptic->force_N);
    }
    std::optional<bool> p_predict;
    if (p_geom == kGeomObstacle && params_.learning_enabled) {
      if (const auto p = predictor_.prediction(c)) {
        if (!p->from_haptics) {
          layers_.predicted_force.data()[i] = static_cast<float>(p->mean_N);
          layers_.predicted_variance.data()[i] = static_cast<float>(p->variance);
          layers_.predicted_entropy.data()[i] = static_cast<float>(p->entropy_nat);
        }
        if (learned) p_predict = p->traversable;
      }
    }
    double p_hat = fusedTraversability(p_haptic, p_geom, p_predict);
    if (cleared_r2 > 0.0) {
      const Eigen::Vector2d center = map_.cellCenter(c);
      if ((center - cleared_center).squaredNorm() <= cleared_r2) p_hat = 1.0;
    }
    layers_.traversable.data()[i] = p_hat > 0.5 ? 1 : 0;
    distance_input.data()[i] =
        p_hat > 0.5 ? (p_geom == kGeomUnknown ? kGeomUnknown : kGeomTraversable) : kGeomObstacle;
  }
  ObstacleDistanceLayers distance = computeObstacleDistance(distance_input, res, params_.distance);
  layers_.obstacle_distance_m = std::move(distance.distance_m);
  layers_.too_close = std::move(distance.too_close);
  layers_.penalty = std::move(distance.penalty);
  // eq. (8) on first read (layers(), informationGainAt()).
  layers_.information_gain = {};
  gain_pending_ = information_gain_enabled_;
}

const TerrainLayers& TerrainModel::layers() const {
  if (gain_pending_) {
    layers_.information_gain = information_gain_.refresh(layers_.elevation, layers_.traversable);
    gain_pending_ = false;
  }
  return layers_;
}

float TerrainModel::informationGainAt(CellIndex c) const {
  if (!gain_pending_) return layers_.information_gain.valueOr(c, 0.f);
  return information_gain_.gainAt(layers_.elevation, layers_.traversable, c);
}

PredictionSummary TerrainModel::predictionSummary() const {
  PredictionSummary s;
  s.haptic_cells = haptics_.size();
  s.training_samples = predictor_.trainingSize();
  const auto& entropy = layers_.predicted_entropy.data();
  const auto& force = layers_.predicted_force.data();
  const bool learned = params_.learning_enabled && predictor_.learned();
  for (std::size_t i = 0; i < layers_.geometric.size(); ++i) {
    if (layers_.geometric.data()[i] != kGeomObstacle || layers_.depression.data()[i] != 0) continue;
    if (!layers_.haptic_force.empty() && std::isfinite(layers_.haptic_force.data()[i])) continue;
    ++s.obstacle_cells;
    const bool has_prediction = learned && i < entropy.size() && std::isfinite(entropy[i]);
    if (has_prediction && entropy[i] < params_.predictor.entropy_threshold_nat) {
      ++s.sure;
    } else {
      ++s.unsure;
    }
    if (has_prediction && force[i] <= params_.predictor.traversable_force_N) {
      ++s.traversable;
    } else {
      ++s.untraversable;
    }
  }
  return s;
}

std::vector<float> TerrainModel::predictionEntropies() const {
  std::vector<float> out;
  for (float e : layers_.predicted_entropy.data()) {
    if (std::isfinite(e)) out.push_back(e);
  }
  return out;
}

void TerrainModel::setInformationGainEnabled(bool enabled) {
  if (enabled != information_gain_enabled_) map_changed_ = true;  // the next refresh() redoes it
  information_gain_enabled_ = enabled;
}

void TerrainModel::setCameraHeight(double camera_height_m) {
  InformationGainParams p = params_.information_gain;
  p.camera_height_m = camera_height_m;
  if (const std::string m = p.validate(); !m.empty()) throw std::invalid_argument(m);
  params_.information_gain = p;
  information_gain_ = InformationGainField(p);
  map_changed_ = true;  // the next refresh() redoes the field
}

double TerrainModel::observedAreaM2() const {
  return static_cast<double>(map_.observedCells()) * map_.resolution() * map_.resolution();
}

void TerrainModel::setThresholds(double step_height_m, double traversable_force_N,
                                 double entropy_threshold_nat) {
  TerrainModelParams next = params_;
  next.geometry.max_step_height_m = step_height_m;
  next.haptic.traversable_force_N = traversable_force_N;
  next.predictor.traversable_force_N = traversable_force_N;
  next.predictor.entropy_threshold_nat = entropy_threshold_nat;
  if (const std::string m = next.validate(); !m.empty()) {
    throw std::invalid_argument("TerrainModel::setThresholds: " + m);
  }
  // Validated as a whole above, so neither setter can throw: all or nothing.
  haptics_.setTraversableForce(traversable_force_N);
  predictor_.setThresholds(traversable_force_N, entropy_threshold_nat);
  // p_geom (eq. 5-6) of every observed cell depends on t_trav, and with it the obstacle set the
  // predictor keeps: recompute them as after a map change. The training set is kept (a sample
  // is never removed, whatever p_geom its cell has now).
  if (next.geometry.max_step_height_m != params_.geometry.max_step_height_m) map_changed_ = true;
  params_ = next;
  thresholds_changed_ = true;
}

namespace {

[[noreturn]] void stateFail(const std::string& file, const std::string& what) {
  throw std::runtime_error("terrain state " + file + ": " + what);
}

// The state's two parts and why saving them is atomic as a whole:
// - hapticStatePath(path) (the "manifest") holds the haptic cells and the training set and
//   names the one map file they belong to by its size and CRC-32 (zlib's; see identify()). It is
//   written by one writeFileAtomically, i.e. one rename: that rename is the instant a save takes
//   effect.
// - The map goes first to mapPartPath(path) ("<path>.new", written atomically too); only after
//   the manifest naming it is in place is it renamed over `path`, the file the elevation
//   mapper's ~load_map reads. A kill between the two renames leaves the new manifest, the new
//   map in "<path>.new" and the old one in `path`: loadState takes the file whose size and CRC
//   the manifest names, so it reads the complete new state; before the manifest's rename it
//   reads the complete old one. A mixed pair never loads.
// - A save starts by finishing a save killed after its manifest (renaming its "<path>.new" into
//   place), so it never overwrites the map the committed manifest still needs.
constexpr const char* kStateMagicV1 = "haptic_exploration_terrain_state 1";
constexpr const char* kStateMagicV2 = "haptic_exploration_terrain_state 2";

std::string mapPartPath(const std::string& path) { return path + ".new"; }

struct FileIdentity {
  bool exists = false;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  bool operator==(const FileIdentity& o) const {
    return exists && o.exists && size == o.size && crc == o.crc;
  }
};

// The CRC-32 of a whole map file would say nothing: a file that ends in the CRC-32 of the bytes
// before it (as ElevationMap's does) always has the CRC-32 0x2144df1c, the CRC's residue. The
// checksum of all bytes but the last four is the one the map file stores (and load verifies).
FileIdentity identify(const std::string& file) {
  FileIdentity id;
  std::ifstream in(file, std::ios::binary);
  if (!in) return id;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return id;
  const std::size_t covered = bytes.size() >= 4 ? bytes.size() - 4 : bytes.size();
  uLong crc = ::crc32(0L, Z_NULL, 0);
  for (std::size_t at = 0; at < covered;) {  // zlib takes uInt lengths
    const std::size_t chunk = std::min<std::size_t>(covered - at, 1u << 30);
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), static_cast<uInt>(chunk));
    at += chunk;
  }
  id.exists = true;
  id.size = bytes.size();
  id.crc = static_cast<std::uint32_t>(crc);
  return id;
}

std::string describe(const FileIdentity& id) {
  if (!id.exists) return "missing";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu bytes, CRC-32 %08x",
                static_cast<unsigned long long>(id.size), static_cast<unsigned>(id.crc));
  return buf;
}

// The map identity a version-2 manifest names on its second line, or nullopt for any other
// first line (version 1 has no such line).
std::optional<FileIdentity> manifestMap(const std::string& manifest_path) {
  std::ifstream in(manifest_path);
  std::string line;
  if (!in || !std::getline(in, line) || line != kStateMagicV2 || !std::getline(in, line)) {
    return std::nullopt;
  }
  std::istringstream s(line);
  std::string word;
  unsigned long long size = 0;
  std::string crc_hex;
  std::string extra;
  if (!(s >> word >> size >> crc_hex) || word != "map" || (s >> extra) || crc_hex.size() != 8 ||
      crc_hex.find_first_not_of("0123456789abcdef") != std::string::npos) {
    return std::nullopt;
  }
  FileIdentity id;
  id.exists = true;
  id.size = size;
  id.crc = static_cast<std::uint32_t>(std::stoul(crc_hex, nullptr, 16));
  return id;
}

// Finishes or clears what a killed save left: "<path>.new" is renamed into place when the
// committed manifest names it (the kill came between the two renames), else it belongs to a
// save that never committed and is removed. Temporary files of killed saves go too.
void recoverState(const std::string& path) {
  const std::string part = mapPartPath(path);
  reclaimPartialFile(part);
  reclaimPartialFile(path);  // left by the map saves of earlier versions
  std::remove((TerrainModel::hapticStatePath(path) + ".tmp").c_str());  // likewise
  const FileIdentity part_id = identify(part);
  if (!part_id.exists) return;
  const std::optional<FileIdentity> named = manifestMap(TerrainModel::hapticStatePath(path));
  if (named && part_id == *named && !(identify(path) == *named)) {
    try {
      renameDurably(part, path);
    } catch (const std::runtime_error& e) {
      stateFail(path, std::string("cannot finish the interrupted save: ") + e.what());
    }
    return;
  }
  std::remove(part.c_str());
}

}  // namespace

void TerrainModel::saveState(const std::string& path) const {
  if (path.empty()) throw std::invalid_argument("TerrainModel::saveState: empty path");
  const std::string haptic_path = hapticStatePath(path);
  const std::string part = mapPartPath(path);
  recoverState(path);
  // 1. The map beside the current one: the committed state still reads `path`.
  map_.save(part);  // std::runtime_error naming the file
  const FileIdentity map_id = identify(part);
  if (!map_id.exists) stateFail(part, "cannot read back the map just written");
  // 2. The manifest with the haptic cells and the training set: the commit.
  std::ostringstream out;
  out << kStateMagicV2 << '\n' << "map " << map_id.size << ' ';
  {
    char crc_hex[16];
    std::snprintf(crc_hex, sizeof crc_hex, "%08x", static_cast<unsigned>(map_id.crc));
    out << crc_hex << '\n';
  }
  haptics_.save(out);
  const std::vector<ForcePredictor::TrainingSample> training = predictor_.trainingSet();
  out << "training 1 " << params_.predictor.descriptorDim() << ' ' << training.size() << '\n';
  out << std::setprecision(17);
  for (const ForcePredictor::TrainingSample& s : training) {
    out << s.cell.x << ' ' << s.cell.y << ' ' << s.force_N;
    for (Eigen::Index i = 0; i < s.descriptor.size(); ++i) out << ' ' << s.descriptor[i];
    out << '\n';
  }
  if (!out) stateFail(haptic_path, "cannot format the haptic cells");
  try {
    writeFileAtomically(haptic_path, out.str());
  } catch (const std::runtime_error& e) {
    std::remove(part.c_str());  // the old state is intact and does not need it
    stateFail(haptic_path, e.what());
  }
  // 3. The new map where the elevation mapper reads it. A kill before this still loads the new
  // state (from the part); the next save or this rename finishes it.
  try {
    renameDurably(part, path);
  } catch (const std::runtime_error& e) {
    stateFail(path, std::string("saved, but the map stays in ") + part + ": " + e.what());
  }
}

void TerrainModel::loadState(const std::string& path) {
  // Everything is built aside and swapped in only when both parts parsed.
  const std::string haptic_path = hapticStatePath(path);
  for (const std::string& file : {path, haptic_path}) {
    std::error_code error;
    if (std::filesystem::is_directory(file, error)) stateFail(file, "is a directory");
  }
  std::ifstream in(haptic_path);
  std::string line;
  if (in && in.peek() == std::ifstream::traits_type::eof()) stateFail(haptic_path, "is empty");
  if (!in) {
    // The map's own error first when it is missing too (the usual mistake: a wrong path).
    if (!identify(path).exists) stateFail(path, "cannot open (no map there)");
    stateFail(haptic_path, "cannot open (saved with the map by saveState)");
  }
  if (!std::getline(in, line) || (line != kStateMagicV1 && line != kStateMagicV2)) {
    stateFail(haptic_path, std::string("line 1: expected '") + kStateMagicV2 + "' (or version 1)");
  }
  const bool versioned_pair = line == kStateMagicV2;
  std::string map_file = path;
  if (versioned_pair) {
    const std::optional<FileIdentity> named = manifestMap(haptic_path);
    if (!named) stateFail(haptic_path, "line 2: expected 'map <bytes> <crc32 as 8 hex digits>'");
    std::getline(in, line);
    const FileIdentity at_path = identify(path);
    if (!(at_path == *named)) {
      const FileIdentity at_part = identify(mapPartPath(path));
      if (!(at_part == *named)) {
        stateFail(haptic_path, "names a map of " + describe(*named) + ", but the map " + path +
                                   " is " + describe(at_path) + " (and " + mapPartPath(path) +
                                   " is " + describe(at_part) +
                                   "): the map and the haptic file do not belong together");
      }
      map_file = mapPartPath(path);  // a save killed after its commit: the new map is here
    }
  }
  ElevationMap map(params_.map);
  map.load(map_file);  // std::runtime_error naming the path and the problem
  std::optional<HapticMap> haptics;
  try {
    haptics.emplace(HapticMap::load(in, params_.haptic));
  } catch (const std::invalid_argument& e) {
    stateFail(haptic_path, std::string("haptic cells (line numbers from line ") +
                               (versioned_pair ? "3" : "2") + "): " + e.what());
  }
  const int dim = params_.predictor.descriptorDim();
  std::size_t count = 0;
  {
    if (!std::getline(in, line)) stateFail(haptic_path, "missing the training set header");
    std::istringstream header(line);
    std::string magic, count_text, junk;
    int version = 0, file_dim = 0;
    if (!(header >> magic >> version >> file_dim >> count_text) || (header >> junk) ||
        magic != "training" || version != 1) {
      stateFail(haptic_path, "expected 'training 1 <descriptor_dim> <count>', got '" + line + "'");
    }
    // Digits only: istream would read "-1" into a size_t as 2^64 - 1.
    if (count_text.find_first_not_of("0123456789") != std::string::npos || count_text.size() > 18) {
      stateFail(haptic_path,
                "the training sample count '" + count_text + "' is not a non-negative integer");
    }
    count = std::stoull(count_text);
    if (file_dim != dim) {
      stateFail(haptic_path, "training descriptors have " + std::to_string(file_dim) +
                                 " entries, this predictor's descriptor has " +
                                 std::to_string(dim));
    }
  }
  // A training sample's descriptor was computed from the map's cells around it (the 3x3
  // neighbourhood for A^AB, the r_hist disc for the histogram), and map cells are never
  // forgotten but by reset(): a sample without one observed cell there was not trained on this
  // map, so the two files do not belong together.
  auto trainedOnThisMap = [&](CellIndex c) {
    if (params_.predictor.descriptor == DescriptorKind::kHistogram) {
      for (const CellIndex o : training_.histogramDisc()) {
        if (map.find(CellIndex{c.x + o.x, c.y + o.y}) != nullptr) return true;
      }
      return false;
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (map.find(CellIndex{c.x + dx, c.y + dy}) != nullptr) return true;
      }
    }
    return false;
  };
  ForcePredictor predictor(params_.predictor);
  std::unordered_set<CellIndex, CellIndexHash> trained;
  Eigen::VectorXd d(dim);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string where =
        "training sample " + std::to_string(i + 1) + " of " + std::to_string(count) + ": ";
    if (!std::getline(in, line)) stateFail(haptic_path, where + "missing (file truncated?)");
    std::istringstream s(line);
    CellIndex c;
    double force_N = 0.0;
    bool ok = static_cast<bool>(s >> c.x >> c.y >> force_N);
    for (int k = 0; ok && k < dim; ++k) ok = static_cast<bool>(s >> d[k]);
    std::string extra;
    if (!ok || (s >> extra)) {
      stateFail(haptic_path, where + "expected 'x y force_N' and " + std::to_string(dim) +
                                 " descriptor values, got '" + line + "'");
    }
    if (haptics->find(c) == nullptr) {
      stateFail(haptic_path, where + "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                 ") has no haptic cell");
    }
    if (!trainedOnThisMap(c)) {
      stateFail(haptic_path, where + "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                 ") has no observed cell around it in the map " + map_file +
                                 ": the map and the haptic file do not belong together");
    }
    if (!trained.insert(c).second) {
      stateFail(haptic_path, where + "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                                 ") appears twice");
    }
    try {
      predictor.addOrUpdateTraining(c, d, force_N);
    } catch (const std::exception& e) {
      stateFail(haptic_path, where + e.what());
    }
  }
  if (in >> line)
    stateFail(haptic_path, "unexpected content after the training set: '" + line + "'");

  map_ = std::move(map);
  haptics_ = std::move(*haptics);
  predictor_ = std::move(predictor);
  training_.restore(predictor_);
  layers_ = TerrainLayers{};
  layers_.resolution_m = map_.resolution();
  gain_pending_ = false;
  map_changed_ = true;
  haptics_changed_ = true;
}

void TerrainModel::reset() {
  map_.clear();
  haptics_.clear();
  predictor_ = ForcePredictor(params_.predictor);
  training_.clear();
  layers_ = TerrainLayers{};
  layers_.resolution_m = map_.resolution();
  gain_pending_ = false;
  map_changed_ = true;
  haptics_changed_ = true;
}

}  // namespace haptic_exploration
