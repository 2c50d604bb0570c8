// Fuzzes HapticMap::load (the haptic half of a terrain state) and HapticMap::loadFile (a haptic
// fuser's file) with arbitrary text. Malformed input must be refused with std::invalid_argument;
// a map that loads must save and load again with the same cells.

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/haptic/haptic_map.hpp"

using haptic_exploration::HapticMap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string path = haptic_exploration::fuzz::scratchPath("fuzz_haptic_file");
  haptic_exploration::fuzz::writeFile(path, text);
  try {
    HapticMap::loadFile(path);
  } catch (const std::invalid_argument&) {
  }
  std::istringstream in(text);
  HapticMap loaded;
  try {
    loaded = HapticMap::load(in);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  std::ostringstream out;
  loaded.save(out);
  std::istringstream again(out.str());
  const HapticMap reloaded = HapticMap::load(again);  // must not throw
  if (reloaded.size() != loaded.size()) {
    std::fprintf(stderr, "haptic_file: %zu cells loaded, %zu after save and load\n", loaded.size(),
                 reloaded.size());
    std::abort();
  }
  return 0;
}
