// Placeholder translation unit so the sim target exists before the simulator lands.
namespace haptic_exploration::sim {
int simTranslationUnit() { return 0; }
}  // namespace haptic_exploration::sim
