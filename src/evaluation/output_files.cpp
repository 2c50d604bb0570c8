#include "haptic_exploration/evaluation/output_files.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "haptic_exploration/common/atomic_file.hpp"

namespace haptic_exploration::evaluation {

void makeOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("cannot create output folder '" + dir + "': " + ec.message());
  }
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, text);
}

}  // namespace haptic_exploration::evaluation
