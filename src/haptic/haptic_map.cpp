#include "haptic_exploration/haptic/haptic_map.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace haptic_exploration {
namespace {
bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

std::string HapticMapParams::validate() const {
  if (!positiveFinite(cell_size_m)) {
    return "HapticMapParams.cell_size_m must be finite and > 0, got " + std::to_string(cell_size_m);
  }
  if (!std::isfinite(bumper_width_m) || bumper_width_m < 0.0) {
    return "HapticMapParams.bumper_width_m must be finite and >= 0, got " +
           std::to_string(bumper_width_m);
  }
  if (!std::isfinite(traversable_force_N) || traversable_force_N < 0.0) {
    return "HapticMapParams.traversable_force_N must be finite and >= 0, got " +
           std::to_string(traversable_force_N);
  }
  const std::string fuser_error = fuser.validate();
  if (!fuser_error.empty()) return "HapticMapParams.fuser: " + fuser_error;
  return {};
}

namespace {
HapticMapParams checked(HapticMapParams p) {
  const std::string error = p.validate();
  if (!error.empty()) throw std::invalid_argument("HapticMap: " + error);
  return p;
}
}  // namespace

HapticMap::HapticMap(HapticMapParams params) : params_(checked(params)), fuser_(params.fuser) {}

CellIndex HapticMap::cellAt(double x_m, double y_m) const {
  const double fx = std::floor(x_m / params_.cell_size_m);
  const double fy = std::floor(y_m / params_.cell_size_m);
  // Checked before the cast: a double beyond int's range cast to int is undefined.
  if (!(std::abs(fx) < kIndexLimit && std::abs(fy) < kIndexLimit)) {
    std::ostringstream msg;
    msg << "HapticMap: point (" << x_m << ", " << y_m << ") m is outside the representable cells"
        << " (|index| < kIndexLimit = " << kIndexLimit << ", +-"
        << kIndexLimit * params_.cell_size_m << " m)";
    throw std::invalid_argument(msg.str());
  }
  return {static_cast<int>(fx), static_cast<int>(fy)};
}

std::vector<CellIndex> HapticMap::bumperCells(const Eigen::Isometry3d& T_map_bumper) const {
  if (!T_map_bumper.matrix().allFinite()) {
    throw std::invalid_argument("HapticMap: T_map_bumper has a non-finite entry");
  }
  const Eigen::Vector3d half_edge = T_map_bumper.linear().col(1) * (0.5 * params_.bumper_width_m);
  const Eigen::Vector2d p0 = (T_map_bumper.translation() - half_edge).head<2>();
  const Eigen::Vector2d p1 = (T_map_bumper.translation() + half_edge).head<2>();
  // Grid traversal of the segment p0 -> p1 (Amanatides & Woo): every cell the edge crosses,
  // each once. The number of steps is fixed by the end cells, so rounding cannot loop.
  const double d = params_.cell_size_m;
  CellIndex c = cellAt(p0.x(), p0.y());
  const CellIndex end = cellAt(p1.x(), p1.y());
  const Eigen::Vector2d dir = p1 - p0;
  const int step_x = end.x > c.x ? 1 : -1;
  const int step_y = end.y > c.y ? 1 : -1;
  int left_x = std::abs(end.x - c.x);
  int left_y = std::abs(end.y - c.y);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto firstCrossing = [d](int cell, int step, double p, double v) {
    if (v == 0.0) return kInf;
    const double boundary = (step > 0 ? cell + 1 : cell) * d;
    return (boundary - p) / v;
  };
  double t_x = left_x > 0 ? firstCrossing(c.x, step_x, p0.x(), dir.x()) : kInf;
  double t_y = left_y > 0 ? firstCrossing(c.y, step_y, p0.y(), dir.y()) : kInf;
  const double dt_x = dir.x() != 0.0 ? d / std::abs(dir.x()) : kInf;
  const double dt_y = dir.y() != 0.0 ? d / std::abs(dir.y()) : kInf;
  std::vector<CellIndex> cells;
  cells.reserve(static_cast<std::size_t>(left_x + left_y + 1));
  cells.push_back(c);
  while (left_x + left_y > 0) {
    if (left_y == 0 || (left_x > 0 && t_x < t_y)) {
      c.x += step_x;
      t_x += dt_x;
      --left_x;
    } else {
      c.y += step_y;
      t_y += dt_y;
      --left_y;
    }
    cells.push_back(c);
  }
  return cells;
}

void HapticMap::checkReading(double force_N, double stamp_s) {
  if (!(force_N >= 0.0 && force_N <= kMaxHapticForce_N)) {
    std::ostringstream msg;
    msg << "HapticMap: force_N = " << force_N << " must be in [0, " << kMaxHapticForce_N
        << "] N (kMaxHapticForce_N)";
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(stamp_s)) throw std::invalid_argument("HapticMap: stamp_s is not finite");
}

void HapticMap::fuseInto(CellIndex cell, double force_N, double stamp_s) {
  Entry& e = cells_[cell];
  FusedForce state{e.cell.force_N, e.cell.variance, e.cell.measurements};
  fuser_.fuse(state, force_N);
  e.cell.force_N = state.force_N;
  e.cell.variance = state.variance;
  e.cell.measurements = state.measurements;
  e.cell.last_stamp_s = stamp_s;
  if (!e.changed) {
    e.changed = true;
    changed_.push_back(cell);
  }
}

std::size_t HapticMap::addReading(const Eigen::Isometry3d& T_map_bumper, double force_N,
                                  double stamp_s) {
  checkReading(force_N, stamp_s);
  scratch_ = bumperCells(T_map_bumper);
  for (const CellIndex c : scratch_) fuseInto(c, force_N, stamp_s);
  return scratch_.size();
}

void HapticMap::addCellReading(CellIndex cell, double force_N, double stamp_s) {
  checkReading(force_N, stamp_s);
  if (!(cell.x > -kIndexLimit && cell.x < kIndexLimit && cell.y > -kIndexLimit &&
        cell.y < kIndexLimit)) {
    throw std::invalid_argument("HapticMap: cell (" + std::to_string(cell.x) + ", " +
                                std::to_string(cell.y) +
                                ") is outside the representable cells (kIndexLimit)");
  }
  fuseInto(cell, force_N, stamp_s);
}

const HapticCell* HapticMap::find(CellIndex cell) const {
  const auto it = cells_.find(cell);
  return it == cells_.end() ? nullptr : &it->second.cell;
}

std::optional<bool> HapticMap::traversable(CellIndex cell) const {
  const HapticCell* c = find(cell);
  if (c == nullptr) return std::nullopt;
  return c->force_N <= params_.traversable_force_N;  // eq. (2): 0 iff F > F_trav
}

void HapticMap::setTraversableForce(double traversable_force_N) {
  HapticMapParams next = params_;
  next.traversable_force_N = traversable_force_N;
  if (const std::string error = next.validate(); !error.empty()) {
    throw std::invalid_argument("HapticMap::setTraversableForce: " + error);
  }
  params_ = next;
}

void HapticMap::clear() {
  cells_.clear();
  changed_.clear();
}

std::vector<CellIndex> HapticMap::takeChangedCells() {
  std::vector<CellIndex> out;
  out.swap(changed_);
  for (const CellIndex c : out) {
    const auto it = cells_.find(c);
    if (it != cells_.end()) it->second.changed = false;
  }
  return out;
}

void HapticMap::save(std::ostream& out) const {
  out << "haptic_map 1 " << std::setprecision(17) << params_.cell_size_m << ' ' << cells_.size()
      << '\n';
  for (const auto& kv : cells_) {
    const HapticCell& c = kv.second.cell;
    out << kv.first.x << ' ' << kv.first.y << ' ' << c.force_N << ' ' << c.variance << ' '
        << c.measurements << ' ' << c.last_stamp_s << '\n';
  }
}

HapticMap HapticMap::loadFile(const std::string& path, HapticMapParams params) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(path + ": " + what); };
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) fail("is a directory, not a haptic file");
  std::ifstream in(path);
  if (!in) fail("cannot open");
  if (in.peek() == std::ifstream::traits_type::eof()) fail("is empty");
  std::optional<HapticMap> loaded;
  try {
    loaded.emplace(load(in, params));
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  HapticMap& map = *loaded;
  // load() stops after its cells (a terrain state goes on with its training set); a haptic file
  // ends there, so anything else is a damaged or foreign file.
  std::size_t line_no = map.size() + 1;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      fail("line " + std::to_string(line_no) + ": unexpected content after the " +
           std::to_string(map.size()) + " cells: '" + line.substr(0, 80) + "'");
    }
  }
  if (in.bad()) fail("read error");
  return std::move(*loaded);
}

HapticMap HapticMap::load(std::istream& in, HapticMapParams params) {
  std::string line;
  std::size_t line_no = 1;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("HapticMap::load: line " + std::to_string(line_no) + ": " + what);
  };
  if (!std::getline(in, line)) fail("empty input");
  std::istringstream header(line);
  std::string magic;
  int version = 0;
  double cell_size = 0.0;
  std::size_t count = 0;
  std::string count_text, extra;
  if (!(header >> magic >> version >> cell_size >> count_text) || magic != "haptic_map" ||
      version != 1 || (header >> extra)) {
    fail("expected 'haptic_map 1 <cell_size_m> <count>'");
  }
  // istream would read "-1" into a size_t as 2^64 - 1: the count is parsed as digits only.
  if (count_text.find_first_not_of("0123456789") != std::string::npos || count_text.size() > 18) {
    fail("the cell count '" + count_text + "' is not a non-negative integer");
  }
  count = static_cast<std::size_t>(std::stoull(count_text));
  if (std::abs(cell_size - params.cell_size_m) > 1e-12) {
    fail("cell size " + std::to_string(cell_size) + " differs from params.cell_size_m " +
         std::to_string(params.cell_size_m));
  }
  HapticMap map(params);
  for (std::size_t i = 0; i < count; ++i) {
    ++line_no;
    if (!std::getline(in, line)) fail("missing cell line (" + std::to_string(count) + " expected)");
    std::istringstream s(line);
    CellIndex c;
    HapticCell cell;
    std::string measurements, junk;
    if (!(s >> c.x >> c.y >> cell.force_N >> cell.variance >> measurements >> cell.last_stamp_s) ||
        (s >> junk)) {
      fail("expected 'x y force_N variance measurements last_stamp_s'");
    }
    if (measurements.find_first_not_of("0123456789") != std::string::npos ||
        measurements.size() > 10 || std::stoull(measurements) == 0 ||
        std::stoull(measurements) > std::numeric_limits<std::uint32_t>::max()) {
      fail("measurements '" + measurements + "' must be an integer in [1, 2^32)");
    }
    cell.measurements = static_cast<std::uint32_t>(std::stoull(measurements));
    if (!(c.x > -kIndexLimit && c.x < kIndexLimit && c.y > -kIndexLimit && c.y < kIndexLimit)) {
      fail("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
           ") is outside the representable cells (|index| < kIndexLimit = 2^20)");
    }
    if (!(cell.force_N >= 0.0 && cell.force_N <= kMaxHapticForce_N) ||
        !(std::isfinite(cell.variance) && cell.variance > 0.0) ||
        !std::isfinite(cell.last_stamp_s)) {
      fail(
          "force_N must be in [0, kMaxHapticForce_N], variance finite and > 0, last_stamp_s "
          "finite");
    }
    const auto inserted = map.cells_.emplace(c, Entry{cell, true});
    if (!inserted.second) {
      fail("cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") appears twice");
    }
    map.changed_.push_back(c);
  }
  return map;
}

}  // namespace haptic_exploration
