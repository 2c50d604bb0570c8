// Fuzzes the world loader (loadWorldFromString: YAML parsing, key and value checks, the
// budgets of world_limits.hpp). Every refusal must be std::runtime_error or
// std::invalid_argument; anything else (a yaml-cpp exception escaping, a crash) is a finding.

#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/world/world_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    haptic_exploration::world::loadWorldFromString(text, "fuzz.yaml");
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
