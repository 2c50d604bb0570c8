#include <cstdio>
#include <haptic_exploration/version.hpp>

int main() {
  std::printf("consumer linked haptic_exploration %s\n", haptic_exploration::versionString());
  return 0;
}
