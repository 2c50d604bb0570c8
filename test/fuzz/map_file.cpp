// Fuzzes ElevationMap::load (the elevation mapper's ~load_map and half of loadState) with a
// file of arbitrary bytes. The first input byte selects the mode: odd, the harness writes the
// CRC-32 of the rest's body into its last four bytes, so the fuzzer gets past the checksum to
// the header and the cell records; even, the rest is written as it is. A map that loads must
// save and load again with the same cells (what is loaded is always savable).

#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

using haptic_exploration::ElevationMap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  haptic_exploration::fuzz::FuzzInput input(data, size);
  const auto mode = input.take<std::uint8_t>();
  std::string bytes = input.rest();
  if ((mode & 1U) != 0 && bytes.size() >= 4) {
    const std::size_t body = bytes.size() - 4;
    const auto crc = static_cast<std::uint32_t>(
        ::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
                static_cast<uInt>(body)));
    for (int k = 0; k < 4; ++k) bytes[body + k] = static_cast<char>((crc >> (8 * k)) & 0xFFU);
  }
  static const std::string path = haptic_exploration::fuzz::scratchPath("fuzz_map_file", ".map");
  static const std::string again = haptic_exploration::fuzz::scratchPath("fuzz_map_file", ".again");
  haptic_exploration::fuzz::writeFile(path, bytes);
  ElevationMap map;
  try {
    map.load(path);
  } catch (const std::runtime_error&) {
    return 0;  // refused, as it should be for almost every input
  }
  map.save(again);  // a loaded map must be savable: an exception here is a finding
  ElevationMap reloaded;
  reloaded.load(again);
  if (reloaded.observedCells() != map.observedCells()) {
    std::fprintf(stderr, "map_file: %zu cells loaded, %zu after save and load\n",
                 map.observedCells(), reloaded.observedCells());
    std::abort();
  }
  return 0;
}
