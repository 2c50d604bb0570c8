// Fuzzes TerrainModel::loadState (the explorer's ~load_state): the input's first four bytes
// (little-endian) give the length of the map file, which the next bytes fill; the rest is the
// haptic file `<path>.haptic` (haptic cells and the training set, and for a version-2 state the
// size and CRC-32 of the map it belongs to). A state that loads must save and load again.

#include <algorithm>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/exploration/terrain_model.hpp"

using haptic_exploration::TerrainModel;
using haptic_exploration::TerrainModelParams;

namespace {

// The parameters the state seeds were saved with (test/fuzz/corpus/README.md); the information
// gain's sensor range is small, as loadState's refresh does not concern the file format.
TerrainModelParams modelParams() {
  TerrainModelParams p;
  p.map.carving_enabled = false;
  p.information_gain.sensor_range_m = 0.2;
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  haptic_exploration::fuzz::FuzzInput input(data, size);
  // One take a statement: the evaluation order of function arguments is unspecified (GCC and
  // clang differ), and the corpus must mean the same input to both.
  const std::size_t declared = input.take<std::uint32_t>();
  const std::size_t map_bytes = std::min(declared, input.remaining());
  const std::string rest = input.rest();
  static const std::string path = haptic_exploration::fuzz::scratchPath("fuzz_state", ".map");
  static const std::string again = haptic_exploration::fuzz::scratchPath("fuzz_state", ".again");
  haptic_exploration::fuzz::writeFile(path, rest.substr(0, map_bytes));
  haptic_exploration::fuzz::writeFile(path + ".haptic", rest.substr(map_bytes));
  TerrainModel model(modelParams());
  try {
    model.loadState(path);
  } catch (const std::runtime_error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  model.saveState(again);  // a loaded state must be savable and load again: a throw is a finding
  TerrainModel reloaded(modelParams());
  reloaded.loadState(again);
  return 0;
}
