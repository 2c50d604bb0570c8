// save_kill_driver: the program scripts/kill_loop_test.py kills at random instants.
//   save_kill_driver save  <map|haptic|state> <dir> <first>   saves states first, first+1, ...
//                                                            (mod kStates) for ever, printing
//                                                            "ready" once and "saved <i>" after
//                                                            each completed save
//   save_kill_driver check <map|haptic|state> <dir>...        loads what is in each folder and
//                                                            prints a line "map <i> haptic <j>"
//                                                            (-1: matches no state) or "broken
//                                                            <reason>" for each
// The states differ in every part (map extent, touched cells, training set), so the check tells
// which state each part came from and a mixed pair shows as two different indices.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "haptic_exploration/common/atomic_file.hpp"
#include "haptic_exploration/exploration/terrain_model.hpp"

namespace {

using namespace haptic_exploration;

constexpr int kStates = 4;

TerrainModelParams modelParams() {
  TerrainModelParams p;
  p.map.carving_enabled = false;
  p.map.min_range_m = 0.0;
  p.map.max_range_m = 100.0;                // the clouds are built in the map frame
  p.information_gain.sensor_range_m = 0.2;  // not under test; the default's field costs seconds
  return p;
}

// State i: a floor of (8 + 2 i) m x 8 m (a map file of 0.6 to 1.1 MB) with a 0.5 m wall strip at
// x = 1.5 m, purple on one side and wood on the other, pushed at i + 2 places on each side.
TerrainModel makeState(int i) {
  TerrainModel model(modelParams());
  const Rgb8 floor{128, 128, 128}, purple{120, 40, 160}, wood{150, 110, 60};
  std::vector<Eigen::Vector3f> pts;
  std::vector<Rgb8> cols;
  for (float x = 0.025f; x < 8.0f + 2.0f * static_cast<float>(i); x += 0.05f) {
    for (float y = -3.975f; y < 4.0f; y += 0.05f) {
      const bool wall = x >= 1.5f && x < 1.6f;
      pts.emplace_back(x, y, wall ? 0.5f : 0.0f);
      cols.push_back(wall ? (y < 0.f ? purple : wood) : floor);
    }
  }
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    cloud.points.col(static_cast<Eigen::Index>(k)) = pts[k];
    cloud.colors[k] = cols[k];
  }
  model.addCloud(Eigen::Isometry3d::Identity(), cloud, 0.0);
  for (int k = 0; k < i + 2; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(1.52, -0.4 - 0.35 * k, 0.05);
    model.addBumperForce(T, 1.0 + 0.01 * k, 0.1 * k);
    T.translation().y() = 0.4 + 0.35 * k;
    model.addBumperForce(T, 5.0 - 0.02 * k, 0.1 * k + 0.05);
  }
  model.refresh();
  return model;
}

std::string fileOf(const std::string& kind, const std::string& dir) {
  if (kind == "map") return dir + "/map.bin";
  if (kind == "haptic") return dir + "/haptic.txt";
  return dir + "/state.map";
}

void save(const TerrainModel& model, const std::string& kind, const std::string& file) {
  if (kind == "map") {
    model.map().save(file);
  } else if (kind == "haptic") {
    std::ostringstream text;
    model.haptics().save(text);
    writeFileAtomically(file, text.str());
  } else {
    model.saveState(file);
  }
}

int indexOfMap(const std::vector<TerrainModel>& states, const ElevationMap& map) {
  for (int i = 0; i < kStates; ++i) {
    if (states[i].map().observedCells() == map.observedCells()) return i;
  }
  return -1;
}

int indexOfHaptics(const std::vector<TerrainModel>& states, const HapticMap& haptics) {
  for (int i = 0; i < kStates; ++i) {
    if (states[i].haptics().size() == haptics.size()) return i;
  }
  return -1;
}

void check(const std::vector<TerrainModel>& states, const std::string& kind,
           const std::string& file) {
  try {
    if (kind == "map") {
      ElevationMap map(modelParams().map);
      map.load(file);
      const int i = indexOfMap(states, map);
      std::printf("map %d haptic %d\n", i, i);
    } else if (kind == "haptic") {
      std::ifstream in(file);
      if (!in) throw std::runtime_error("cannot open " + file);
      const HapticMap haptics = HapticMap::load(in, modelParams().haptic);
      const int i = indexOfHaptics(states, haptics);
      std::printf("map %d haptic %d\n", i, i);
    } else {
      TerrainModel model(modelParams());
      model.loadState(file);
      const int m = indexOfMap(states, model.map());
      int h = indexOfHaptics(states, model.haptics());
      // The training set belongs to the haptic cells: a third part that must agree.
      if (h >= 0 && states[h].predictor().trainingSize() != model.predictor().trainingSize()) {
        h = -1;
      }
      std::printf("map %d haptic %d\n", m, h);
    }
  } catch (const std::exception& e) {
    std::printf("broken %s\n", e.what());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: save_kill_driver save KIND DIR FIRST | check KIND DIR...\n");
    return 2;
  }
  const std::string mode = argv[1], kind = argv[2], dir = argv[3];
  if (kind != "map" && kind != "haptic" && kind != "state") {
    std::fprintf(stderr, "save_kill_driver: kind must be map, haptic or state\n");
    return 2;
  }
  std::vector<TerrainModel> states;
  for (int i = 0; i < kStates; ++i) states.push_back(makeState(i));
  const std::string file = fileOf(kind, dir);
  if (mode == "check") {
    for (int a = 3; a < argc; ++a) check(states, kind, fileOf(kind, argv[a]));
    return 0;
  }
  if (mode != "save" || argc < 5) {
    std::fprintf(stderr, "save_kill_driver: expected 'save KIND DIR FIRST' or 'check KIND DIR'\n");
    return 2;
  }
  int i = std::atoi(argv[4]) % kStates;
  std::printf("ready\n");
  std::fflush(stdout);
  for (;;) {
    save(states[i], kind, file);
    std::printf("saved %d\n", i);
    std::fflush(stdout);
    i = (i + 1) % kStates;
  }
}
