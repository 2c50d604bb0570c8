#pragma once
// Where a report goes: its folder and files written so that a reader never sees half a file.

#include <string>

namespace haptic_exploration::evaluation {

/// Creates `dir` (and parents). @throw std::runtime_error naming the folder if that fails.
void makeOutputDirectory(const std::string& dir);

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
/// @throw std::runtime_error naming the file if it cannot be written.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace haptic_exploration::evaluation
