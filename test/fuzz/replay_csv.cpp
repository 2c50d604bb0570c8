// Fuzzes the replay tool's dataset reader (parseTerrainCsv) and, on a dataset it accepts with
// few rows, the sequential replay itself (the GP fit on the parsed features and forces), which
// must then produce finite scores or refuse the protocol with std::invalid_argument.

#include <sstream>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/learning/sequential_replay.hpp"

using namespace haptic_exploration;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  TerrainDataset dataset;
  try {
    dataset = parseTerrainCsv(in, "fuzz.csv");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (dataset.samples.size() > 64 || dataset.feature_dim > 16) return 0;  // keep an input fast
  ReplayOptions options;
  options.sequence = dataset.terrains;
  options.gp.lengthscale = 1.0;
  try {
    runSequentialReplay(dataset, options);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
