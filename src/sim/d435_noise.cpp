#include "haptic_exploration/sim/d435_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace haptic_exploration::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Each pixel's normal deviate comes from a fixed table of 2^16 standard-normal samples picked by
// 16 random bits: an exact N(0, 1) per pixel would cost more than the whole rasterisation
// (~25 ns x 76800 pixels). The table is normalised to mean 0 and variance 1 exactly, so the noise
// is unbiased and has the documented sigma; 2^16 distinct values are plenty for a sensor whose
// depth is quantised to 1 mm anyway.
constexpr int kNormalTableBits = 16;
constexpr std::uint64_t kLow16 = 0xFFFFu;
constexpr std::uint32_t kZeroDeviate = 1u << kNormalTableBits;  // the table's trailing 0
constexpr float kPer16 = 1.0f / 65536.0f;  // 16 random bits -> uniform in [0, 1)
constexpr float kNoEdge = std::numeric_limits<float>::infinity();  // no depth edge at a pixel

// SplitMix64 (Steele, Lea, Flood 2014): a tiny, well-mixed, fully specified generator, so the
// noise is the same on every platform (std::normal_distribution is implementation-defined).
std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<float> makeNormalTable() {
  const std::size_t n = std::size_t{1} << kNormalTableBits;
  std::vector<double> samples(n);
  std::uint64_t state = 1;
  for (std::size_t i = 0; i < n; i += 2) {
    // Box-Muller on uniforms in (0, 1].
    const double u1 = (static_cast<double>(splitMix64(state) >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(splitMix64(state) >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    samples[i] = r * std::cos(2.0 * kPi * u2);
    samples[i + 1] = r * std::sin(2.0 * kPi * u2);
  }
  double mean = 0.0;
  for (const double s : samples) mean += s;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (const double s : samples) var += (s - mean) * (s - mean);
  var /= static_cast<double>(n);
  const double scale = 1.0 / std::sqrt(var);
  std::vector<float> table(n + 1, 0.0f);  // entry n: the zero deviate of a pixel without noise
  for (std::size_t i = 0; i < n; ++i) table[i] = static_cast<float>((samples[i] - mean) * scale);
  return table;
}

const std::vector<float>& normalTable() {
  static const std::vector<float> table = makeNormalTable();
  return table;
}

// Uniform integer in [0, n) from 32 random bits (Lemire's multiply-shift).
int below(std::uint64_t bits32, int n) {
  return static_cast<int>(((bits32 & 0xFFFFFFFFull) * static_cast<std::uint64_t>(n)) >> 32);
}

// A fraction in [0, 1] as a threshold on 16 random bits: bits < threshold with that probability.
std::uint64_t threshold16(double fraction) {
  return static_cast<std::uint64_t>(std::lround(fraction * 65536.0));
}

const D435NoiseParams& validated(const D435NoiseParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("D435NoiseParams: " + error);
  return params;
}

}  // namespace

std::string D435NoiseParams::validate() const {
  std::ostringstream msg;
  const auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto fraction = [](double v) { return v >= 0.0 && v <= 1.0; };
  if (!nonNegative(sigma_base_m)) {
    msg << "sigma_base_m = " << sigma_base_m << " must be finite and >= 0";
  } else if (!nonNegative(sigma_range2_per_m)) {
    msg << "sigma_range2_per_m = " << sigma_range2_per_m << " must be finite and >= 0";
  } else if (!fraction(mismatch_fraction)) {
    msg << "mismatch_fraction = " << mismatch_fraction << " must be in [0, 1]";
  } else if (!(std::isfinite(mismatch_max_px) && mismatch_max_px >= 0.5)) {
    msg << "mismatch_max_px = " << mismatch_max_px << " must be finite and >= 0.5";
  } else if (!(std::isfinite(focal_baseline_px_m) && focal_baseline_px_m > 0.0)) {
    msg << "focal_baseline_px_m = " << focal_baseline_px_m << " must be finite and > 0";
  } else if (!(std::isfinite(edge_relative_jump) && edge_relative_jump > 0.0)) {
    msg << "edge_relative_jump = " << edge_relative_jump << " must be finite and > 0";
  } else if (!fraction(edge_flying_fraction)) {
    msg << "edge_flying_fraction = " << edge_flying_fraction << " must be in [0, 1]";
  } else if (!fraction(edge_hole_fraction) || edge_hole_fraction + edge_flying_fraction > 1.0) {
    msg << "edge_hole_fraction = " << edge_hole_fraction
        << " must be in [0, 1 - edge_flying_fraction = " << 1.0 - edge_flying_fraction << "]";
  } else if (hole_blobs < 0) {
    msg << "hole_blobs = " << hole_blobs << " must be >= 0";
  } else if (!(hole_max_radius_width_fraction >= 0.0 && hole_max_radius_width_fraction <= 1.0)) {
    msg << "hole_max_radius_width_fraction = " << hole_max_radius_width_fraction
        << " must be in [0, 1]";
  } else if (dark_luminance_max < -1 || dark_luminance_max > 255) {
    msg << "dark_luminance_max = " << dark_luminance_max << " must be in [-1, 255] (-1: none)";
  } else if (!fraction(dark_invalid_fraction)) {
    msg << "dark_invalid_fraction = " << dark_invalid_fraction << " must be in [0, 1]";
  }
  return msg.str();
}

D435Noise::D435Noise(D435NoiseParams params) : params_(validated(params)) {
  if (params_.enabled) normalTable();  // built once per process, before the first frame
}

std::vector<float> D435Noise::rangePerDepth(const CameraIntrinsics& k) {
  std::vector<float> ratio(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height));
  for (int v = 0; v < k.height; ++v) {
    const double y = (v - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      const double x = (u - k.cx) / k.fx;
      ratio[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
            static_cast<std::size_t>(u)] = static_cast<float>(std::sqrt(1.0 + x * x + y * y));
    }
  }
  return ratio;
}

void D435Noise::apply(std::vector<float>& depth_m, int width, int height,
                      const std::vector<float>& range_per_depth, const std::vector<Rgb8>& color,
                      std::uint64_t seed) {
  const std::size_t n =
      static_cast<std::size_t>(std::max(0, width)) * static_cast<std::size_t>(std::max(0, height));
  if (width <= 0 || height <= 0 || depth_m.size() != n || range_per_depth.size() != n ||
      !(color.empty() || color.size() == n)) {
    throw std::invalid_argument(
        "D435Noise::apply: depth_m, range_per_depth and color (unless empty) must hold width x "
        "height pixels");
  }
  if (!params_.enabled) return;
  const D435NoiseParams& o = params_;
  const auto w = static_cast<std::size_t>(width);

  for (float& z : depth_m) {  // NaN, inf and z <= 0 are no return; branch-free, it vectorises
    const bool valid = (z > 0.0f) & (z <= std::numeric_limits<float>::max());
    z = valid ? z : 0.0f;
  }
  // Depth edges: across(i) is the nearest depth across an edge from pixel i, the least z_j of its
  // 4-neighbours with z_i - z_j > jump z_j (both returns valid, so z_j is the nearer), 0 if none.
  // Gathered per pixel rather than scattered per pair, so that each pass over a row is
  // branch-free and vectorises.
  across_.resize(n);
  const float jump = static_cast<float>(o.edge_relative_jump);
  const auto h = static_cast<std::size_t>(height);
  for (std::size_t v = 0; v < h; ++v) {
    const float* row = depth_m.data() + v * w;
    float* out = across_.data() + v * w;
    // out[k] = min(out[k], z_j) over k < count for z_i = far[k], z_j = near[k].
    const auto gather = [jump](float* out, const float* far, const float* near, std::size_t count) {
      for (std::size_t k = 0; k < count; ++k) {
        const float zj = near[k];
        const bool edge = (zj > 0.0f) & (far[k] - zj > jump * zj);  // no branch: it vectorises
        const float candidate = edge ? zj : kNoEdge;
        out[k] = candidate < out[k] ? candidate : out[k];
      }
    };
    std::fill(out, out + w, kNoEdge);
    gather(out + 1, row + 1, row, w - 1);  // left neighbours
    gather(out, row, row + 1, w - 1);      // right neighbours
    if (v > 0) gather(out, row, row - w, w);
    if (v + 1 < h) gather(out, row, row + w, w);
    for (std::size_t u = 0; u < w; ++u) out[u] = out[u] == kNoEdge ? 0.0f : out[u];
  }

  // Dark pixels: the colour's luminance.
  const bool dark_rule = !color.empty() && o.dark_luminance_max >= 0 && o.dark_invalid_fraction > 0;
  if (dark_rule) {
    static_assert(sizeof(Rgb8) == 3, "Rgb8 must be packed RGB");
    grey_.resize(n);
    const cv::Mat rgb(height, width, CV_8UC3, const_cast<Rgb8*>(color.data()));
    cv::Mat grey(height, width, CV_8UC1, grey_.data());
    cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  }

  const std::vector<float>& table = normalTable();
  const std::uint64_t mismatch_threshold = threshold16(o.mismatch_fraction);
  const std::uint64_t dark_threshold = threshold16(o.dark_invalid_fraction);
  const std::uint64_t hole_threshold = threshold16(o.edge_hole_fraction);
  const std::uint64_t flying_threshold = threshold16(o.edge_hole_fraction + o.edge_flying_fraction);
  const float sigma_a = static_cast<float>(o.sigma_base_m);
  const float sigma_b = static_cast<float>(o.sigma_range2_per_m);
  const float mismatch_span = static_cast<float>(o.mismatch_max_px - 0.5);
  const float inv_fb = static_cast<float>(1.0 / o.focal_baseline_px_m);
  const auto dark_max = static_cast<std::uint8_t>(std::max(0, o.dark_luminance_max));
  std::uint64_t rng = seed;
  splitMix64(rng);

  // The per-pixel draws; the axial noise's deviate, as its table index, is kept for the pass below.
  deviate_index_.assign(n, kZeroDeviate);
  for (std::size_t i = 0; i < n; ++i) {
    const float z = depth_m[i];
    if (z == 0.0f) continue;
    // 64 bits a pixel: the normal deviate, the mismatch draw, the dark draw, the edge draw.
    const std::uint64_t bits = splitMix64(rng);
    if (dark_rule && grey_[i] <= dark_max && ((bits >> 32) & kLow16) < dark_threshold) {
      depth_m[i] = 0.0f;
      continue;
    }
    float moved = z;  // the pixel moves along its ray
    if (across_[i] > 0.0f) {
      const std::uint64_t edge_draw = bits >> 48;
      if (edge_draw < hole_threshold) {
        depth_m[i] = 0.0f;
        continue;
      }
      if (edge_draw < flying_threshold) {
        const float near = across_[i];
        moved = near + static_cast<float>(splitMix64(rng) & kLow16) * kPer16 * (z - near);
      }
    }
    if (((bits >> 16) & kLow16) < mismatch_threshold) {
      const std::uint64_t m = splitMix64(rng);
      const float magnitude = 0.5f + static_cast<float>(m & kLow16) * kPer16 * mismatch_span;
      const float dd = (m & 0x10000u) != 0 ? magnitude : -magnitude;
      moved *= std::max(0.05f, 1.0f + z * dd * inv_fb);  // (z + z^2 dd / (f B)) / z
    }
    depth_m[i] = moved;
    deviate_index_[i] = static_cast<std::uint32_t>(bits & kLow16);
  }
  // Axial noise along the ray: range r = z q with q = r / z, r + sigma(r) n, so z + sigma(r) n / q.
  // Branch-free, and the table reads are independent of each other, so their cache misses overlap;
  // a pixel without a return has z = 0 and n = 0 (kZeroDeviate) and stays 0.
  for (std::size_t i = 0; i < n; ++i) {
    const float z = depth_m[i];
    const float q = range_per_depth[i];
    const float r = z * q;
    const float deviate = table[deviate_index_[i]];
    depth_m[i] = std::max(0.0f, z + deviate * (sigma_a + sigma_b * r * r) / q);
  }

  // Holes.
  const int max_radius =
      std::max(1, static_cast<int>(std::lround(o.hole_max_radius_width_fraction * width)));
  for (int b = 0; b < o.hole_blobs; ++b) {
    const std::uint64_t c = splitMix64(rng);
    const std::uint64_t r = splitMix64(rng);
    const int cu = below(c, width), cv = below(c >> 32, height), rad = 1 + below(r, max_radius);
    for (int v = std::max(0, cv - rad); v <= std::min(height - 1, cv + rad); ++v) {
      for (int u = std::max(0, cu - rad); u <= std::min(width - 1, cu + rad); ++u) {
        if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= rad * rad) {
          depth_m[static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u)] = 0.0f;
        }
      }
    }
  }
}

ColoredPointCloud D435Noise::apply(const ColoredPointCloud& exact, int width, int height,
                                   std::uint64_t seed) {
  if (width <= 0 || height <= 0 ||
      exact.size() != static_cast<Eigen::Index>(width) * static_cast<Eigen::Index>(height)) {
    throw std::invalid_argument("D435Noise::apply: exact must hold width * height points");
  }
  const std::size_t n = static_cast<std::size_t>(exact.size());
  cloud_depth_.resize(n);
  cloud_ratio_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = exact.points.col(static_cast<Eigen::Index>(i));
    const bool valid = p.allFinite() && p.z() > 0.0f;
    cloud_depth_[i] = valid ? p.z() : 0.0f;
    cloud_ratio_[i] = valid ? p.norm() / p.z() : 1.0f;
  }
  apply(cloud_depth_, width, height, cloud_ratio_, exact.colors, seed);
  ColoredPointCloud out = exact;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    auto p = out.points.col(static_cast<Eigen::Index>(i));
    if (cloud_depth_[i] == 0.0f) {
      p.setConstant(nan);
    } else {
      p *= cloud_depth_[i] / p.z();
    }
  }
  return out;
}

}  // namespace haptic_exploration::sim
