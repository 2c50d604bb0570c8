// ElevationMap's file format: save() and load(), a versioned, CRC32-checksummed little-endian
// binary file written atomically.
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "elevation_map_carver.hpp"
#include "haptic_exploration/common/atomic_file.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

namespace {

// ---- file format helpers ---------------------------------------------------------------------

constexpr char kMagic[8] = {'H', 'X', 'E', 'M', 'A', 'P', '2', '5'};
// magic, version, record bytes, flags, cell size, epoch, cell count.
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 4 + 8 + 8 + 8;
// x, y (int32), height, variance, last update (float32), r, g, b, observations (uint8).
constexpr std::size_t kRecordBytes = 4 + 4 + 4 + 4 + 4 + 4;
constexpr std::size_t kCrcBytes = 4;

// CRC-32 (IEEE 802.3, the checksum of zip and PNG), zlib's.
std::uint32_t crc32(const unsigned char* data, std::size_t n) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = ::crc32(crc, data, chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

bool hostIsLittleEndian() {
  const std::uint16_t probe = 1;
  unsigned char b = 0;
  std::memcpy(&b, &probe, 1);
  return b == 1;
}

template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// The one test of a record, for load() and, before writing, for save().
bool recordLoads(CellIndex c, const ElevationCell& e) {
  return ElevationMap::CellTree::representable(c) && std::isfinite(e.height_m) &&
         (std::isfinite(e.variance_m2) && e.variance_m2 > 0.0f) && std::isfinite(e.last_update_s);
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("ElevationMap: '" + path + "': " + what);
}

}  // namespace

void ElevationMap::save(const std::string& path) const {
  if (!hostIsLittleEndian()) fail("save() supports little-endian hosts only", path);
  std::vector<unsigned char> buf;
  buf.reserve(kHeaderBytes + cells_.size() * kRecordBytes + kCrcBytes);
  for (const char ch : kMagic) buf.push_back(static_cast<unsigned char>(ch));
  put<std::uint32_t>(buf, kFileVersion);
  put<std::uint32_t>(buf, static_cast<std::uint32_t>(kRecordBytes));
  put<std::uint32_t>(buf, has_epoch_ ? 1u : 0u);
  put<double>(buf, params_.cell_size_m);
  put<double>(buf, epoch_s_);
  put<std::uint64_t>(buf, static_cast<std::uint64_t>(cells_.size()));
  // What load() would refuse is not written: the old file stays and the error names the cell
  // (integrate() refuses the inputs that could produce one).
  bool all_loadable = true;
  CellIndex bad_cell{};
  cells_.forEach([&](CellIndex c, const ElevationCell& e) {
    if (all_loadable && !recordLoads(c, e)) {
      all_loadable = false;
      bad_cell = c;
    }
  });
  if (!all_loadable) {
    fail("cell (" + std::to_string(bad_cell.x) + ", " + std::to_string(bad_cell.y) +
             ") has a non-finite height, variance or update time; not saved (the file would "
             "not load)",
         path);
  }
  cells_.forEach([&](CellIndex c, const ElevationCell& e) {
    put<std::int32_t>(buf, c.x);
    put<std::int32_t>(buf, c.y);
    put<float>(buf, e.height_m);
    put<float>(buf, e.variance_m2);
    put<float>(buf, e.last_update_s);
    buf.push_back(e.color.r);
    buf.push_back(e.color.g);
    buf.push_back(e.color.b);
    buf.push_back(e.observations);
  });
  put<std::uint32_t>(buf, crc32(buf.data(), buf.size()));

  // Atomic replace: a reader sees the old file or the complete new one, never a torn write.
  try {
    writeFileAtomically(path,
                        std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
  } catch (const std::runtime_error& e) {
    fail(e.what(), path);
  }
}

void ElevationMap::load(const std::string& path) {
  if (!hostIsLittleEndian()) fail("load() supports little-endian hosts only", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open file", path);
  const std::vector<unsigned char> buf((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  if (in.bad()) fail("read error", path);
  if (buf.size() < kHeaderBytes + kCrcBytes) {
    if (buf.size() >= sizeof(kMagic) && std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
      fail("bad magic: not an elevation map file", path);
    fail("truncated: " + std::to_string(buf.size()) + " bytes is shorter than the header", path);
  }
  const unsigned char* p = buf.data();
  if (std::memcmp(p, kMagic, sizeof(kMagic)) != 0)
    fail("bad magic: not an elevation map file", path);
  const auto version = get<std::uint32_t>(p + 8);
  if (version != kFileVersion) {
    fail("unsupported file version " + std::to_string(version) + " (this build reads version " +
             std::to_string(kFileVersion) + ")",
         path);
  }
  const auto record_bytes = get<std::uint32_t>(p + 12);
  const auto flags = get<std::uint32_t>(p + 16);
  const auto cell_size = get<double>(p + 20);
  const auto epoch = get<double>(p + 28);
  const auto count = get<std::uint64_t>(p + 36);
  if (record_bytes != kRecordBytes) {
    fail("corrupt header: record size " + std::to_string(record_bytes) +
             " != " + std::to_string(kRecordBytes),
         path);
  }
  const std::uint64_t max_count = (buf.size() - kHeaderBytes - kCrcBytes) / kRecordBytes;
  if (count > max_count || buf.size() != kHeaderBytes + count * kRecordBytes + kCrcBytes) {
    if (count <= (std::numeric_limits<std::uint64_t>::max() - kHeaderBytes) / kRecordBytes &&
        buf.size() < kHeaderBytes + count * kRecordBytes + kCrcBytes) {
      fail("truncated: header announces " + std::to_string(count) + " cells (" +
               std::to_string(kHeaderBytes + count * kRecordBytes + kCrcBytes) +
               " bytes) but the file has " + std::to_string(buf.size()) + " bytes",
           path);
    }
    fail("corrupt: file size " + std::to_string(buf.size()) + " does not match the " +
             std::to_string(count) + " cells the header announces",
         path);
  }
  const std::size_t body = buf.size() - kCrcBytes;
  const auto stored_crc = get<std::uint32_t>(p + body);
  const std::uint32_t actual_crc = crc32(p, body);
  if (stored_crc != actual_crc) fail("checksum mismatch: the file is corrupt", path);
  if (!(cell_size == params_.cell_size_m)) {
    std::ostringstream s;
    s << "cell size " << cell_size << " m differs from this map's " << params_.cell_size_m << " m";
    fail(s.str(), path);
  }
  if ((flags & ~1u) != 0 || !std::isfinite(epoch)) fail("corrupt header: flags or epoch", path);

  // Build aside, swap in only when everything parsed: the map is untouched on failure.
  CellTree cells;
  CellIndex bmin{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  CellIndex bmax{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  const unsigned char* r = p + kHeaderBytes;
  for (std::uint64_t i = 0; i < count; ++i, r += kRecordBytes) {
    const CellIndex c{get<std::int32_t>(r), get<std::int32_t>(r + 4)};
    ElevationCell e;
    e.height_m = get<float>(r + 8);
    e.variance_m2 = get<float>(r + 12);
    e.last_update_s = get<float>(r + 16);
    e.color = {r[20], r[21], r[22]};
    e.observations = r[23];
    if (!recordLoads(c, e)) fail("bad cell record " + std::to_string(i), path);
    bool inserted = false;
    cells.insert(c, inserted) = e;
    if (!inserted) fail("duplicate cell record " + std::to_string(i), path);
    bmin = {std::min(bmin.x, c.x), std::min(bmin.y, c.y)};
    bmax = {std::max(bmax.x, c.x), std::max(bmax.y, c.y)};
  }
  if (count > 0) {
    const double span_m =
        static_cast<double>(std::max(std::int64_t{bmax.x} - bmin.x, std::int64_t{bmax.y} - bmin.y) +
                            1) *
        params_.cell_size_m;
    if (!(span_m <= params_.max_extent_m)) {
      std::ostringstream s;
      s << "its cells span " << span_m
        << " m, beyond this map's max_extent_m = " << params_.max_extent_m << " m";
      fail(s.str(), path);
    }
  }
  cells_.swap(cells);
  has_bounds_ = count > 0;
  bounds_min_ = has_bounds_ ? bmin : CellIndex{};
  bounds_max_ = has_bounds_ ? bmax : CellIndex{};
  has_epoch_ = (flags & 1u) != 0;
  epoch_s_ = epoch;
  clouds_integrated_ = 0;
  if (carver_) carver_ = std::make_unique<Carver>(params_.carving_resolution_m);
}

}  // namespace haptic_exploration
