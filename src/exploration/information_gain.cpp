#include "haptic_exploration/exploration/information_gain.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace haptic_exploration {
namespace {

bool sameGeometry(const GridLayer<float>& a, const GridLayer<std::uint8_t>& b) {
  return a.origin() == b.origin() && a.width() == b.width() && a.height() == b.height();
}

bool sameBits(float a, float b) {
  std::uint32_t ua, ub;
  std::memcpy(&ua, &a, sizeof ua);
  std::memcpy(&ub, &b, sizeof ub);
  return ua == ub;
}

// Cells of the 8-connected digital line from (0,0) to (tx,ty), excluding (0,0).
template <class Emit>
void traceLine(int tx, int ty, Emit&& emit) {
  const int adx = std::abs(tx), ady = std::abs(ty);
  const int sx = tx > 0 ? 1 : -1, sy = ty > 0 ? 1 : -1;
  int err = adx - ady;
  int x = 0, y = 0;
  while (x != tx || y != ty) {
    const int e2 = 2 * err;
    if (e2 > -ady) {
      err -= ady;
      x += sx;
    }
    if (e2 < adx) {
      err += adx;
      y += sy;
    }
    if (!emit(x, y)) return;
  }
}

}  // namespace

std::string InformationGainParams::validate() const {
  if (!(std::isfinite(sensor_range_m) && sensor_range_m > 0.0)) {
    return "InformationGainParams.sensor_range_m must be finite and > 0";
  }
  if (!(std::isfinite(camera_height_m) && camera_height_m > 0.0)) {
    return "InformationGainParams.camera_height_m must be finite and > 0";
  }
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    return "InformationGainParams.resolution_m must be finite and > 0";
  }
  if (sensor_range_m / resolution_m > 1000.0) {
    return "InformationGainParams.sensor_range_m / resolution_m must be <= 1000 cells";
  }
  return {};
}

GridLayer<float> cellInformationLayer(const GridLayer<float>& elevation) {
  GridLayer<float> out(elevation.origin(), elevation.width(), elevation.height(), 0.f);
  const int w = elevation.width(), h = elevation.height();
  const std::vector<float>& e = elevation.data();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!std::isnan(e[i])) continue;
      int k = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h ||
              std::isnan(e[static_cast<std::size_t>(ny) * w + nx])) {
            ++k;
          }
        }
      }
      out.data()[i] = cellInformation(k);
    }
  }
  return out;
}

InformationGainField::InformationGainField(InformationGainParams params) : params_(params) {
  if (const std::string error = params_.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
  buildRayTree();
}

void InformationGainField::buildRayTree() {
  const double range_cells = params_.sensor_range_m / params_.resolution_m;
  const int r = static_cast<int>(std::floor(range_cells + 1e-9));
  radius_cells_ = r;
  pad_ = r + 1;
  const int side = 2 * r + 1;
  const double r2 = range_cells * range_cells * (1.0 + 1e-12);
  const auto inDisc = [&](int x, int y) {
    return std::abs(x) <= r && std::abs(y) <= r && double(x) * x + double(y) * y <= r2;
  };
  std::vector<int> node_of(static_cast<std::size_t>(side) * side, -1);
  const auto slot = [&](int x, int y) {
    return static_cast<std::size_t>(y + r) * side + static_cast<std::size_t>(x + r);
  };
  std::vector<int> tdx{0}, tdy{0}, tparent{-1};
  node_of[slot(0, 0)] = 0;
  const auto insertLine = [&](int tx, int ty) {
    int prev = 0;
    traceLine(tx, ty, [&](int x, int y) {
      if (!inDisc(x, y)) return false;
      int& id = node_of[slot(x, y)];
      if (id < 0) {
        id = static_cast<int>(tdx.size());
        tdx.push_back(x);
        tdy.push_back(y);
        tparent.push_back(prev);
      }
      prev = id;
      return true;
    });
  };
  // The fan: lines to every rim cell of the disc, then to any cell the fan missed.
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      if (!inDisc(x, y)) continue;
      if (!inDisc(x + 1, y) || !inDisc(x - 1, y) || !inDisc(x, y + 1) || !inDisc(x, y - 1)) {
        insertLine(x, y);
      }
    }
  }
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      if (inDisc(x, y) && node_of[slot(x, y)] < 0) insertLine(x, y);
    }
  }

  // Pre-order layout: a subtree is the contiguous range [i, subtree_end[i]).
  const std::size_t n = tdx.size();
  std::vector<std::vector<int>> children(n);
  for (std::size_t i = 1; i < n; ++i)
    children[static_cast<std::size_t>(tparent[i])].push_back(int(i));
  std::vector<int> order;
  order.reserve(n);
  std::vector<int> new_index(n, -1);
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    new_index[static_cast<std::size_t>(v)] = static_cast<int>(order.size());
    order.push_back(v);
    const auto& c = children[static_cast<std::size_t>(v)];
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  dx_.assign(n, 0);
  dy_.assign(n, 0);
  parent_.assign(n, -1);
  subtree_end_.assign(n, 0);
  inv_distance_.assign(n, 0.f);
  visible_slope_.assign(n, 0.f);
  for (std::size_t k = 0; k < n; ++k) {
    const auto old = static_cast<std::size_t>(order[k]);
    dx_[k] = tdx[old];
    dy_[k] = tdy[old];
    parent_[k] = tparent[old] < 0 ? -1 : new_index[static_cast<std::size_t>(tparent[old])];
    if (k > 0) {
      const double d_m = std::hypot(double(dx_[k]), double(dy_[k])) * params_.resolution_m;
      inv_distance_[k] = static_cast<float>(1.0 / d_m);
      visible_slope_[k] = static_cast<float>(-params_.camera_height_m / d_m);
    }
  }
  // Subtree ends: walking backwards, a node's end is the max of its children's ends.
  for (std::size_t k = 0; k < n; ++k) subtree_end_[k] = static_cast<int>(k) + 1;
  for (std::size_t k = n; k-- > 1;) {
    const auto p = static_cast<std::size_t>(parent_[k]);
    subtree_end_[p] = std::max(subtree_end_[p], subtree_end_[k]);
  }
  // Subtree bounding boxes (children follow their parent in pre-order: walk backwards).
  box_min_x_ = dx_;
  box_max_x_ = dx_;
  box_min_y_ = dy_;
  box_max_y_ = dy_;
  for (std::size_t k = n; k-- > 1;) {
    const auto p = static_cast<std::size_t>(parent_[k]);
    box_min_x_[p] = std::min(box_min_x_[p], box_min_x_[k]);
    box_max_x_[p] = std::max(box_max_x_[p], box_max_x_[k]);
    box_min_y_[p] = std::min(box_min_y_[p], box_min_y_[k]);
    box_max_y_[p] = std::max(box_max_y_[p], box_max_y_[k]);
  }
  // Test for "no unknown cell below" at every 4th ring of Chebyshev distance on subtrees large
  // enough to pay for four integral-image look-ups.
  box_check_.assign(n, 0);
  for (std::size_t k = 1; k < n; ++k) {
    const int ring = std::max(std::abs(dx_[k]), std::abs(dy_[k]));
    const bool ring_ok = ring == 2 || ring == 5 || ring == 9 || ring == 15 || ring == 24;
    box_check_[k] = (ring_ok && subtree_end_[k] - static_cast<int>(k) >= 16) ? 1 : 0;
  }
  box_offsets_.assign(4 * n, 0);
  min_visible_slope_ = static_cast<float>(-params_.camera_height_m / params_.sensor_range_m);
  max_slope_.assign(n, 0.f);
  offset_.assign(n, 0);
  offset_stride_ = -1;
}

void InformationGainField::prepare(const GridLayer<float>& elevation, CellBox box) {
  const int w = elevation.width(), h = elevation.height();
  const int pw = w + 2 * pad_, ph = h + 2 * pad_;
  if (pw != pw_ || ph != ph_ || elevation_pad_.size() != std::size_t(pw) * ph) {
    pw_ = pw;
    ph_ = ph;
    elevation_pad_.assign(std::size_t(pw) * ph, std::numeric_limits<float>::infinity());
    info9_pad_.assign(std::size_t(pw) * ph, 0);
    integral_.assign(std::size_t(pw + 1) * (ph + 1), 0);
  }
  if (offset_stride_ != pw_) {
    for (std::size_t k = 0; k < offset_.size(); ++k) {
      offset_[k] = static_cast<std::ptrdiff_t>(dy_[k]) * pw_ + dx_[k];
    }
    const std::ptrdiff_t iw = pw_ + 1;
    for (std::size_t k = 0; k < offset_.size(); ++k) {
      const std::ptrdiff_t x0 = box_min_x_[k], x1 = box_max_x_[k] + 1;
      const std::ptrdiff_t y0 = box_min_y_[k], y1 = box_max_y_[k] + 1;
      box_offsets_[4 * k + 0] = y1 * iw + x1;
      box_offsets_[4 * k + 1] = y1 * iw + x0;
      box_offsets_[4 * k + 2] = y0 * iw + x1;
      box_offsets_[4 * k + 3] = y0 * iw + x0;
    }
    offset_stride_ = pw_;
  }
  const CellIndex o = elevation.origin();
  const std::vector<float>& e = elevation.data();
  // Local (layer) coordinates of the box; elevations in it, eq. (7) in it dilated by one.
  const int x0 = std::max(box.min.x - o.x, 0), x1 = std::min(box.max.x - o.x, w - 1);
  const int y0 = std::max(box.min.y - o.y, 0), y1 = std::min(box.max.y - o.y, h - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      elevation_pad_[std::size_t(y + pad_) * pw_ + (x + pad_)] = e[std::size_t(y) * w + x];
    }
  }
  const auto unknown = [&](int x, int y) {
    return x < 0 || y < 0 || x >= w || y >= h || std::isnan(e[std::size_t(y) * w + x]);
  };
  for (int y = std::max(y0 - 1, 0); y <= std::min(y1 + 1, h - 1); ++y) {
    for (int x = std::max(x0 - 1, 0); x <= std::min(x1 + 1, w - 1); ++x) {
      std::uint8_t v = 0;
      if (unknown(x, y)) {
        int k = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx != 0 || dy != 0) && unknown(x + dx, y + dy)) ++k;
          }
        }
        v = static_cast<std::uint8_t>(k + 1);  // 9 * eq. (7), exact in integers
      }
      info9_pad_[std::size_t(y + pad_) * pw_ + (x + pad_)] = v;
    }
  }
  // Integral image: S(x, y) = sum of info9 over [0, x) x [0, y) (padded coordinates).
  // Rows above the first changed eq. (7) row keep their sums.
  const std::size_t iw = std::size_t(pw_) + 1;
  for (int y = std::max(y0 - 1, 0) + pad_; y < ph_; ++y) {
    std::int32_t row = 0;
    for (int x = 0; x < pw_; ++x) {
      row += info9_pad_[std::size_t(y) * pw_ + x];
      integral_[(std::size_t(y) + 1) * iw + x + 1] = integral_[std::size_t(y) * iw + x + 1] + row;
    }
  }
}

template <bool kSkipEmpty>
float InformationGainField::sourceGain(int px, int py, float ground_m) const {
  const std::size_t p = std::size_t(py) * pw_ + px;
  const std::int32_t* sat = integral_.data() + std::size_t(py) * (pw_ + 1) + px;
  const std::ptrdiff_t* box = box_offsets_.data();
  const std::uint8_t* check = box_check_.data();
  const float z_sensor = ground_m + static_cast<float>(params_.camera_height_m);
  const float* elev = elevation_pad_.data() + p;
  const std::uint8_t* info = info9_pad_.data() + p;
  const std::ptrdiff_t* off = offset_.data();
  const int* parent = parent_.data();
  const int* end = subtree_end_.data();
  const float* inv_d = inv_distance_.data();
  const float* visible = visible_slope_.data();
  float* ms = max_slope_.data();  // max blocking slope on the path root..node inclusive
  const float cutoff = min_visible_slope_;
  const int n = static_cast<int>(parent_.size());
  ms[0] = -std::numeric_limits<float>::infinity();
  std::uint32_t sum9 = 0;
  int i = 1;
  while (i < n) {
    const float before = ms[parent[i]];
    if (before > cutoff) {  // hidden up to the sensor range: skip the whole subtree
      i = end[i];
      continue;
    }
    if (kSkipEmpty && check[i]) {
      const std::ptrdiff_t* b = box + 4 * i;
      if (sat[b[0]] - sat[b[1]] - sat[b[2]] + sat[b[3]] == 0) {  // no unknown cell below
        ms[i] = before;  // (not read: the subtree is skipped)
        i = end[i];
        continue;
      }
    }
    const float v = elev[off[i]];
    if (std::isnan(v)) {  // unknown: a target, and transparent
      if (before <= visible[i]) sum9 += info[off[i]];
      ms[i] = before;
    } else {  // known (or +inf outside the layer): may block
      const float s = (v - z_sensor) * inv_d[i];
      ms[i] = s > before ? s : before;
    }
    ++i;
  }
  return static_cast<float>(sum9) / 9.f;
}

float InformationGainField::sourceAt(const GridLayer<float>& elevation,
                                     const GridLayer<std::uint8_t>& traversable, int x, int y) {
  const int w = elevation.width();
  const std::size_t i = std::size_t(y) * w + x;
  const float ground = elevation.data()[i];
  if (traversable.data()[i] == 0 || std::isnan(ground)) return 0.f;
  // Any unknown cell in the sensor square? (integral image, padded coordinates)
  const std::size_t iw = std::size_t(pw_) + 1;
  const int r = radius_cells_;
  const std::size_t px0 = std::size_t(x + pad_ - r), px1 = std::size_t(x + pad_ + r + 1);
  const std::size_t py0 = std::size_t(y + pad_ - r), py1 = std::size_t(y + pad_ + r + 1);
  const std::int32_t any = integral_[py1 * iw + px1] - integral_[py0 * iw + px1] -
                           integral_[py1 * iw + px0] + integral_[py0 * iw + px0];
  if (any == 0) return 0.f;
  ++last_traversals_;
  // Mostly unknown around: subtree tests would rarely skip anything.
  const bool sparse = any < 9 * (2 * r + 1) * (2 * r + 1) / 2;
  return sparse ? sourceGain<true>(x + pad_, y + pad_, ground)
                : sourceGain<false>(x + pad_, y + pad_, ground);
}

void InformationGainField::computeSources(const GridLayer<float>& elevation,
                                          const GridLayer<std::uint8_t>& traversable, CellBox box) {
  const int w = elevation.width(), h = elevation.height();
  const CellIndex o = elevation.origin();
  const int x0 = std::max(box.min.x - o.x, 0), x1 = std::min(box.max.x - o.x, w - 1);
  const int y0 = std::max(box.min.y - o.y, 0), y1 = std::min(box.max.y - o.y, h - 1);
  std::vector<float>& f = field_.data();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x)
      f[std::size_t(y) * w + x] = sourceAt(elevation, traversable, x, y);
  }
}

void InformationGainField::keepInputs(const GridLayer<float>& elevation,
                                      const GridLayer<std::uint8_t>& traversable) {
  last_elevation_ = elevation;
  last_traversable_ = traversable;
}

const GridLayer<float>& InformationGainField::compute(const GridLayer<float>& elevation,
                                                      const GridLayer<std::uint8_t>& traversable) {
  if (!sameGeometry(elevation, traversable)) {
    throw std::invalid_argument(
        "InformationGainField: traversable must have the elevation layer's origin and size");
  }
  field_ = GridLayer<float>(elevation.origin(), elevation.width(), elevation.height(), 0.f);
  last_traversals_ = 0;
  // Force a fresh padded copy (the border must be +inf / 0 again).
  pw_ = ph_ = 0;
  elevation_pad_.clear();
  const CellIndex o = elevation.origin();
  const CellBox all{o, {o.x + elevation.width() - 1, o.y + elevation.height() - 1}};
  if (!elevation.empty()) {
    prepare(elevation, all);
    computeSources(elevation, traversable, all);
  }
  pad_holds_last_ = true;
  keepInputs(elevation, traversable);
  has_field_ = true;
  return field_;
}

const GridLayer<float>& InformationGainField::update(const GridLayer<float>& elevation,
                                                     const GridLayer<std::uint8_t>& traversable,
                                                     CellBox changed) {
  if (!sameGeometry(elevation, traversable)) {
    throw std::invalid_argument(
        "InformationGainField: traversable must have the elevation layer's origin and size");
  }
  if (!has_field_ || field_.origin() != elevation.origin() || field_.width() != elevation.width() ||
      field_.height() != elevation.height()) {
    return compute(elevation, traversable);
  }
  if (changed.max.x < changed.min.x || changed.max.y < changed.min.y || elevation.empty()) {
    return field_;
  }
  last_traversals_ = 0;
  if (pad_holds_last_) {
    prepare(elevation, changed);
  } else {  // gainAt() left other layers in the padded copies
    pw_ = ph_ = 0;
    elevation_pad_.clear();
    const CellIndex o = elevation.origin();
    prepare(elevation, CellBox{o, {o.x + elevation.width() - 1, o.y + elevation.height() - 1}});
  }
  pad_holds_last_ = true;
  const int reach = radius_cells_ + 1;
  computeSources(elevation, traversable,
                 CellBox{{changed.min.x - reach, changed.min.y - reach},
                         {changed.max.x + reach, changed.max.y + reach}});
  keepInputs(elevation, traversable);
  return field_;
}

const GridLayer<float>& InformationGainField::refresh(const GridLayer<float>& elevation,
                                                      const GridLayer<std::uint8_t>& traversable) {
  if (!sameGeometry(elevation, traversable)) {
    throw std::invalid_argument(
        "InformationGainField: traversable must have the elevation layer's origin and size");
  }
  const int w = elevation.width(), h = elevation.height();
  const CellIndex o = elevation.origin();
  const CellIndex lo = last_elevation_.origin();
  const int lw = last_elevation_.width(), lh = last_elevation_.height();
  // A window that lost cells turns them into "outside" (blocking, no target) for the sources
  // near its new border; only a window that keeps all of the previous one is compared.
  const bool keeps_last =
      o.x <= lo.x && o.y <= lo.y && o.x + w >= lo.x + lw && o.y + h >= lo.y + lh;
  if (!has_field_ || elevation.empty() || last_elevation_.empty() || !keeps_last) {
    return compute(elevation, traversable);
  }
  const std::vector<float>& e = elevation.data();
  const std::vector<float>& le = last_elevation_.data();
  const std::vector<std::uint8_t>& t = traversable.data();
  const std::vector<std::uint8_t>& lt = last_traversable_.data();
  // Integral image of "elevation changed" (cells new to the window included) over the new window.
  const std::size_t iw = std::size_t(w) + 1;
  changed_integral_.assign(iw * (std::size_t(h) + 1), 0);
  bool any_changed = false;
  for (int y = 0; y < h; ++y) {
    std::int32_t row = 0;
    const int ly = y + o.y - lo.y;
    for (int x = 0; x < w; ++x) {
      const int lx = x + o.x - lo.x;
      const bool inside = lx >= 0 && ly >= 0 && lx < lw && ly < lh;
      const bool changed =
          !inside || !sameBits(e[std::size_t(y) * w + x], le[std::size_t(ly) * lw + lx]);
      row += changed ? 1 : 0;
      changed_integral_[(std::size_t(y) + 1) * iw + x + 1] =
          changed_integral_[std::size_t(y) * iw + x + 1] + row;
    }
    any_changed = any_changed || row > 0;
  }
  GridLayer<float> old_field = std::move(field_);
  field_ = GridLayer<float>(o, w, h, 0.f);
  last_traversals_ = 0;
  // Without any changed elevation the window is the previous one (it keeps the previous window and
  // has no new cell) and the padded copies still hold these elevations, unless gainAt() used them.
  if (any_changed || !pad_holds_last_) {
    // A fresh padded copy, as compute() makes (the border must be +inf / 0).
    pw_ = ph_ = 0;
    elevation_pad_.clear();
    prepare(elevation, CellBox{o, {o.x + w - 1, o.y + h - 1}});
  }
  const int reach = radius_cells_ + 1;
  std::vector<float>& f = field_.data();
  for (int y = 0; y < h; ++y) {
    const int ly = y + o.y - lo.y;
    const std::size_t ry0 = std::size_t(std::max(y - reach, 0));
    const std::size_t ry1 = std::size_t(std::min(y + reach + 1, h));
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      const int lx = x + o.x - lo.x;
      const std::size_t rx0 = std::size_t(std::max(x - reach, 0));
      const std::size_t rx1 = std::size_t(std::min(x + reach + 1, w));
      const std::int32_t near =
          changed_integral_[ry1 * iw + rx1] - changed_integral_[ry0 * iw + rx1] -
          changed_integral_[ry1 * iw + rx0] + changed_integral_[ry0 * iw + rx0];
      if (near == 0 && t[i] == lt[std::size_t(ly) * lw + lx]) {
        // Nothing this source reads changed (its own cell is unchanged, so it was in the window).
        f[i] = old_field.data()[std::size_t(ly) * lw + lx];
      } else {
        f[i] = sourceAt(elevation, traversable, x, y);
      }
    }
  }
  pad_holds_last_ = true;
  keepInputs(elevation, traversable);
  return field_;
}

float InformationGainField::gainAt(const GridLayer<float>& elevation,
                                   const GridLayer<std::uint8_t>& traversable, CellIndex c) {
  if (!sameGeometry(elevation, traversable)) {
    throw std::invalid_argument(
        "InformationGainField: traversable must have the elevation layer's origin and size");
  }
  if (!elevation.contains(c)) return 0.f;
  const CellIndex o = elevation.origin();
  pw_ = ph_ = 0;
  elevation_pad_.clear();
  prepare(elevation, CellBox{o, {o.x + elevation.width() - 1, o.y + elevation.height() - 1}});
  pad_holds_last_ = false;
  const std::size_t traversals = last_traversals_;
  const float gain = sourceAt(elevation, traversable, c.x - o.x, c.y - o.y);
  last_traversals_ = traversals;
  return gain;
}

}  // namespace haptic_exploration
