#pragma once
// What the fuzz harnesses share: the entry point's declaration and a reader that takes typed
// values off the front of a fuzzer's byte string (zero once the bytes run out), so that every
// byte string is a valid input.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace haptic_exploration::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <class T>
  T take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_);
    if (n > 0) std::memcpy(&value, data_, n);
    data_ += n;
    size_ -= n;
    return value;
  }
  /// The bytes not taken yet.
  std::string rest() const { return std::string(reinterpret_cast<const char*>(data_), size_); }
  std::size_t remaining() const { return size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace haptic_exploration::fuzz

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace haptic_exploration::fuzz {

/// A file of this process's own in the temporary directory, `<stem>.<pid><suffix>`, that
/// writeFile() replaces (the loaders under test read paths, not memory).
inline std::string scratchPath(const std::string& stem, const std::string& suffix = "") {
  return (std::filesystem::temp_directory_path() /
          (stem + "." + std::to_string(::getpid()) + suffix))
      .string();
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace haptic_exploration::fuzz
