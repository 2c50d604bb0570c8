// ElevationMap::integrate against a straightforward per-point reference of the same fusion rule,
// bit for bit, on noisy D435-like frames: the blocked, precomputed hot loop of the map must fuse
// exactly what the rule says.
//
// The rule, per cloud: points outside [min_range_m, max_range_m] or the index range are skipped;
// the top band drops a point lying more than top_band_sigmas of its own sigma plus half a cell
// below the highest point of its cell in this cloud; consecutive remaining points of one cell
// form a run, gated against the cell as it was when the run began (a rejected taller point
// multiplies the variance by rejection_variance_growth at once), and the accepted ones are
// applied in information form when the run ends, with the colour blended by its weight.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "haptic_exploration/map/elevation_map.hpp"
#include "test_support/d435_noise.hpp"
#include "test_support/synthetic_scene.hpp"

namespace haptic_exploration {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The rule above, one point at a time, on a std::map; float arithmetic as the map does it.
class ReferenceFusion {
 public:
  explicit ReferenceFusion(const ElevationMapParams& p) : p_(p) {}

  IntegrationStats integrate(const Eigen::Isometry3d& T, const ColoredPointCloud& cloud,
                             double stamp_s) {
    IntegrationStats s;
    if (cloud.size() == 0) return s;
    s.changed_min = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    s.changed_max = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
    if (!has_epoch_) {
      epoch_ = stamp_s;
      has_epoch_ = true;
    }
    const float t_rel = static_cast<float>(stamp_s - epoch_);
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    const float min2 = static_cast<float>(p_.min_range_m * p_.min_range_m);
    const float max2 = static_cast<float>(p_.max_range_m * p_.max_range_m);
    const float inv_cell = static_cast<float>(1.0 / p_.cell_size_m);
    const float limit = static_cast<float>(ElevationMap::kIndexLimit - 1);
    const float sa = static_cast<float>(p_.noise_sigma_base_m);
    const float sb = static_cast<float>(p_.noise_sigma_range2_per_m);
    const float gate2 = static_cast<float>(p_.outlier_gate_sigmas * p_.outlier_gate_sigmas);
    const float growth = static_cast<float>(p_.rejection_variance_growth);
    const float min_var = static_cast<float>(p_.min_variance_m2);
    const float band_sigmas = static_cast<float>(p_.top_band_sigmas);
    const float band_slack = static_cast<float>(0.5 * p_.cell_size_m);

    struct Point {
      bool used = false;
      CellIndex c;
      float z = 0.0f, sigma = 0.0f;
    };
    std::vector<Point> pts(static_cast<std::size_t>(cloud.size()));
    std::map<CellIndex, float> top;
    for (Eigen::Index i = 0; i < cloud.size(); ++i) {
      const float px = cloud.points(0, i), py = cloud.points(1, i), pz = cloud.points(2, i);
      const float r2 = px * px + py * py + pz * pz;
      if (!(r2 >= min2 && r2 <= max2)) {
        ++(std::isfinite(r2) ? s.points_out_of_range : s.points_invalid);
        continue;
      }
      const float fx = (R(0, 0) * px + R(0, 1) * py + R(0, 2) * pz + t.x()) * inv_cell;
      const float fy = (R(1, 0) * px + R(1, 1) * py + R(1, 2) * pz + t.y()) * inv_cell;
      const float z = R(2, 0) * px + R(2, 1) * py + R(2, 2) * pz + t.z();
      if (!(std::fabs(fx) < limit && std::fabs(fy) < limit)) {
        ++s.points_out_of_range;
        continue;
      }
      Point& q = pts[static_cast<std::size_t>(i)];
      q.used = true;
      q.c = {static_cast<int>(std::floor(fx)), static_cast<int>(std::floor(fy))};
      q.z = z;
      q.sigma = sa + sb * r2;
      auto it = top.emplace(q.c, z).first;
      it->second = std::max(it->second, z);
      ++s.points_used;
    }

    bool in_run = false;
    CellIndex run_cell;
    float h0 = 0, v0 = 0, sum_w = 0, sum_wd = 0;
    int n = 0, r = 0, g = 0, b = 0;
    const auto endRun = [&] {
      if (!in_run) return;
      ElevationCell& c = cells_[run_cell];
      if (n == 0) {
        c.variance_m2 = v0;
        return;
      }
      const float info = 1.0f / v0 + sum_w;
      const float k = sum_w / info;
      c.height_m = h0 + sum_wd / info;
      c.variance_m2 = std::max(1.0f / info, min_var);
      const int obs = std::min(255, c.observations + n);
      c.observations = static_cast<std::uint8_t>(obs);
      const float w_mean = static_cast<float>(n) / static_cast<float>(obs);
      const float w_ema = std::min(1.0f, static_cast<float>(p_.color_min_weight) * n);
      const float w = std::min(1.0f, std::max(k, std::max(w_mean, w_ema)));
      const int w16 = static_cast<int>(w * 65536.0f + 0.5f);
      const float inv_n = 1.0f / static_cast<float>(n);
      const int mean[3] = {static_cast<std::uint8_t>(r * inv_n + 0.5f),
                           static_cast<std::uint8_t>(g * inv_n + 0.5f),
                           static_cast<std::uint8_t>(b * inv_n + 0.5f)};
      std::uint8_t* ch[3] = {&c.color.r, &c.color.g, &c.color.b};
      for (int j = 0; j < 3; ++j)
        *ch[j] = static_cast<std::uint8_t>(*ch[j] + (((mean[j] - *ch[j]) * w16 + 32768) >> 16));
    };
    for (Eigen::Index i = 0; i < cloud.size(); ++i) {
      const Point& q = pts[static_cast<std::size_t>(i)];
      if (!q.used) continue;
      const float meas_var = q.sigma * q.sigma;
      if (band_sigmas > 0.0f && q.z < top[q.c] - band_sigmas * q.sigma - band_slack) {
        ++s.points_gated;
        continue;
      }
      const Rgb8 col = cloud.colors[static_cast<std::size_t>(i)];
      if (!in_run || q.c != run_cell) {
        endRun();
        in_run = true;
        run_cell = q.c;
        sum_w = sum_wd = 0;
        n = r = g = b = 0;
        s.changed_min = {std::min(s.changed_min.x, q.c.x), std::min(s.changed_min.y, q.c.y)};
        s.changed_max = {std::max(s.changed_max.x, q.c.x), std::max(s.changed_max.y, q.c.y)};
        auto it = cells_.find(q.c);
        if (it == cells_.end()) {
          ElevationCell& c = cells_[q.c];
          c.height_m = q.z;
          c.variance_m2 = std::max(meas_var, min_var);
          c.color = col;
          c.observations = 1;
          c.last_update_s = t_rel;
          ++s.cells_created;
          ++s.cells_updated;
          h0 = c.height_m;
          v0 = c.variance_m2;
          continue;
        }
        if (it->second.last_update_s != t_rel) {  // not yet touched at this stamp
          it->second.last_update_s = t_rel;
          ++s.cells_updated;
        }
        h0 = it->second.height_m;
        v0 = it->second.variance_m2;
      }
      const float d = q.z - h0;
      if (d * d <= gate2 * (v0 + meas_var)) {
        const float w = 1.0f / meas_var;
        sum_w += w;
        sum_wd += w * d;
        ++n;
        r += col.r;
        g += col.g;
        b += col.b;
      } else {
        ++s.points_gated;
        if (d > 0.0f) v0 = std::min(v0 * growth, 1.0f);
      }
    }
    endRun();
    return s;
  }

  const std::map<CellIndex, ElevationCell>& cells() const { return cells_; }

 private:
  ElevationMapParams p_;
  std::map<CellIndex, ElevationCell> cells_;
  bool has_epoch_ = false;
  double epoch_ = 0.0;
};

synthetic::Scene boxScene() {
  synthetic::Scene scene;
  scene.floor_color = {170, 200, 230};
  scene.boxes.push_back({{0.8, -0.6, 0.0}, {1.2, -0.2, 0.25}, {139, 90, 43}});
  scene.boxes.push_back({{1.5, 0.3, 0.0}, {2.0, 0.8, 0.4}, {139, 90, 43}});
  scene.boxes.push_back({{1.0, 0.9, 0.0}, {1.02, 1.8, 1.0}, {120, 60, 150}});
  scene.boxes.push_back({{3.2, -3.0, 0.0}, {3.3, 3.0, 1.0}, {235, 235, 235}});
  return scene;
}

void expectSameFusion(const ElevationMapParams& params) {
  ElevationMap map(params);
  ReferenceFusion reference(params);
  const synthetic::Scene scene = boxScene();
  const auto k = synthetic::intrinsics(320, 240);
  synthetic::RenderOptions options;
  options.keep_invalid = true;
  std::mt19937 rng(7);
  double stamp = 0.0;
  std::size_t gated = 0, used = 0;
  for (int frame = 0; frame < 6; ++frame) {
    const auto T = synthetic::cameraPose({0.1 * (frame % 3), 0.05 * frame, 0.3}, 0.1 * (frame - 3),
                                         25.0 * kPi / 180.0);
    const ColoredPointCloud exact = synthetic::render(scene, T, k, options);
    const ColoredPointCloud noisy =
        synthetic::applyD435Noise(exact, k.width, k.height, synthetic::D435NoiseOptions{}, rng);
    for (const ColoredPointCloud* cloud : {&noisy, &exact}) {
      stamp += 0.5;
      const IntegrationStats a = map.integrate(T, *cloud, stamp);
      const IntegrationStats b = reference.integrate(T, *cloud, stamp);
      EXPECT_EQ(a.points_used, b.points_used) << "frame " << frame;
      EXPECT_EQ(a.points_invalid, b.points_invalid) << "frame " << frame;
      EXPECT_EQ(a.points_out_of_range, b.points_out_of_range) << "frame " << frame;
      EXPECT_EQ(a.points_gated, b.points_gated) << "frame " << frame;
      EXPECT_EQ(a.cells_created, b.cells_created) << "frame " << frame;
      EXPECT_EQ(a.cells_updated, b.cells_updated) << "frame " << frame;
      EXPECT_EQ(a.changed_min, b.changed_min) << "frame " << frame;
      EXPECT_EQ(a.changed_max, b.changed_max) << "frame " << frame;
      gated += a.points_gated;
      used += a.points_used;
    }
  }
  // The frames exercise the rejection paths, not only the accepting one.
  EXPECT_GT(gated, used / 20);
  ASSERT_EQ(map.observedCells(), reference.cells().size());
  std::size_t differing = 0;
  map.forEachCell([&](CellIndex c, const ElevationCell& e) {
    const auto it = reference.cells().find(c);
    if (it == reference.cells().end() || std::memcmp(&e, &it->second, sizeof(ElevationCell)) != 0) {
      ++differing;
    }
  });
  EXPECT_EQ(differing, 0u);
}

TEST(ElevationMapFusion, NoisyFramesFuseBitForBitAsThePerPointReference) {
  ElevationMapParams p;
  p.carving_enabled = false;
  expectSameFusion(p);
}

TEST(ElevationMapFusion, WithoutTheTopBandTooAndWithANearMinimumRange) {
  ElevationMapParams p;
  p.carving_enabled = false;
  p.top_band_sigmas = 0.0;
  p.min_range_m = 0.6;
  p.max_range_m = 3.0;
  expectSameFusion(p);
}

}  // namespace
}  // namespace haptic_exploration
