#include "haptic_exploration/learning/appearance_descriptor.hpp"

#include <array>
#include <atomic>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace haptic_exploration {
namespace {

// One cached colour: cvtColor's 8-bit L, a, b and the nearest prototype.
struct Entry {
  std::uint8_t L, a, b, prototype;
};
constexpr int kBlockBits = 4;                                     // 16 values per channel per block
constexpr int kBlockSide = 1 << kBlockBits;                       // 16
constexpr int kBlockSize = kBlockSide * kBlockSide * kBlockSide;  // 4096 colours
constexpr int kBlocksPerSide = 256 / kBlockSide;
constexpr int kBlockCount = kBlocksPerSide * kBlocksPerSide * kBlocksPerSide;
using Block = std::array<Entry, kBlockSize>;

constexpr std::array<Rgb8, kColorPrototypeCount> kPrototypeRgb{{{255, 255, 255},
                                                                {0, 0, 0},
                                                                {128, 128, 128},
                                                                {0, 0, 255},
                                                                {0, 128, 0},
                                                                {255, 0, 0},
                                                                {150, 75, 0},
                                                                {255, 0, 255}}};
constexpr std::array<const char*, kColorPrototypeCount> kPrototypeNames{
    {"white", "black", "grey", "blue", "green", "red", "brown", "magenta"}};

// Lab of the prototypes through the same 8-bit cvtColor, decoded.
std::array<LabColor, kColorPrototypeCount> prototypeLab();

LabColor decode(std::uint8_t L, std::uint8_t a, std::uint8_t b) {
  return {L * (100.0 / 255.0), a - 128.0, b - 128.0};
}

std::uint8_t nearest(const LabColor& c, const std::array<LabColor, kColorPrototypeCount>& protos) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kColorPrototypeCount; ++i) {
    const double dL = c.L - protos[static_cast<std::size_t>(i)].L;
    const double da = c.a - protos[static_cast<std::size_t>(i)].a;
    const double db = c.b - protos[static_cast<std::size_t>(i)].b;
    const double d = dL * dL + da * da + db * db;
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return static_cast<std::uint8_t>(best);
}

class LabCache {
 public:
  LabCache() : protos_(prototypeLab()) {
    for (auto& b : blocks_) b.store(nullptr, std::memory_order_relaxed);
  }
  ~LabCache() {
    for (auto& b : blocks_) delete b.load(std::memory_order_relaxed);
  }
  LabCache(const LabCache&) = delete;
  LabCache& operator=(const LabCache&) = delete;

  const Entry& lookup(Rgb8 c) {
    const int bi = ((c.r >> kBlockBits) * kBlocksPerSide + (c.g >> kBlockBits)) * kBlocksPerSide +
                   (c.b >> kBlockBits);
    const Block* block = blocks_[static_cast<std::size_t>(bi)].load(std::memory_order_acquire);
    if (block == nullptr) block = fill(bi, c);
    const int m = kBlockSide - 1;
    const int ei = (((c.r & m) << kBlockBits) | (c.g & m)) << kBlockBits | (c.b & m);
    return (*block)[static_cast<std::size_t>(ei)];
  }

 private:
  const Block* fill(int bi, Rgb8 c) {
    const int r0 = c.r & ~(kBlockSide - 1), g0 = c.g & ~(kBlockSide - 1),
              b0 = c.b & ~(kBlockSide - 1);
    cv::Mat rgb(1, kBlockSize, CV_8UC3);
    auto* px = rgb.ptr<cv::Vec3b>(0);
    for (int i = 0; i < kBlockSize; ++i) {
      px[i] = cv::Vec3b(static_cast<std::uint8_t>(r0 + (i >> (2 * kBlockBits))),
                        static_cast<std::uint8_t>(g0 + ((i >> kBlockBits) & (kBlockSide - 1))),
                        static_cast<std::uint8_t>(b0 + (i & (kBlockSide - 1))));
    }
    cv::Mat lab;
    cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
    auto block = std::make_unique<Block>();
    const auto* lp = lab.ptr<cv::Vec3b>(0);
    for (int i = 0; i < kBlockSize; ++i) {
      Entry& e = (*block)[static_cast<std::size_t>(i)];
      e.L = lp[i][0];
      e.a = lp[i][1];
      e.b = lp[i][2];
      e.prototype = nearest(decode(e.L, e.a, e.b), protos_);
    }
    // Publish; if another thread won the race, use its (identical) block.
    Block* expected = nullptr;
    Block* mine = block.get();
    if (blocks_[static_cast<std::size_t>(bi)].compare_exchange_strong(
            expected, mine, std::memory_order_acq_rel, std::memory_order_acquire)) {
      block.release();
      return mine;
    }
    return expected;
  }

  std::array<LabColor, kColorPrototypeCount> protos_;
  std::array<std::atomic<Block*>, kBlockCount> blocks_;
};

std::array<LabColor, kColorPrototypeCount> prototypeLab() {
  cv::Mat rgb(1, kColorPrototypeCount, CV_8UC3);
  for (int i = 0; i < kColorPrototypeCount; ++i) {
    const Rgb8 p = kPrototypeRgb[static_cast<std::size_t>(i)];
    rgb.at<cv::Vec3b>(0, i) = cv::Vec3b(p.r, p.g, p.b);
  }
  cv::Mat lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
  std::array<LabColor, kColorPrototypeCount> out{};
  for (int i = 0; i < kColorPrototypeCount; ++i) {
    const auto v = lab.at<cv::Vec3b>(0, i);
    out[static_cast<std::size_t>(i)] = decode(v[0], v[1], v[2]);
  }
  return out;
}

LabCache& cache() {
  static LabCache instance;  // thread-safe initialisation (C++11 magic statics)
  return instance;
}

}  // namespace

LabColor labColor(Rgb8 rgb) {
  const Entry& e = cache().lookup(rgb);
  return decode(e.L, e.a, e.b);
}

Eigen::Vector2d abDescriptor(Rgb8 rgb) {
  const Entry& e = cache().lookup(rgb);
  return Eigen::Vector2d(e.a - 128.0, e.b - 128.0) / kAbDescriptorScale;
}

Rgb8 prototypeColor(ColorPrototype p) { return kPrototypeRgb[static_cast<std::size_t>(p)]; }
const char* prototypeName(ColorPrototype p) { return kPrototypeNames[static_cast<std::size_t>(p)]; }

ColorPrototype nearestPrototype(Rgb8 rgb) {
  return static_cast<ColorPrototype>(cache().lookup(rgb).prototype);
}

std::string HistogramDescriptorParams::validate() const {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    return "HistogramDescriptorParams.radius_m must be finite and >= 0, got " +
           std::to_string(radius_m);
  }
  if (!std::isfinite(cell_size_m) || cell_size_m <= 0.0) {
    return "HistogramDescriptorParams.cell_size_m must be finite and > 0, got " +
           std::to_string(cell_size_m);
  }
  if (radius_m / cell_size_m > 1000.0) {
    return "HistogramDescriptorParams.radius_m is more than 1000 cells";
  }
  return {};
}

std::vector<CellIndex> histogramDiscOffsets(const HistogramDescriptorParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("histogramDiscOffsets: " + error);
  const double r = params.radius_m / params.cell_size_m;
  const int ri = static_cast<int>(std::floor(r + 1e-9));
  const double r2 = r * r + 1e-9;  // a centre exactly on the circle counts (r = 3 cells)
  std::vector<CellIndex> out;
  for (int dy = -ri; dy <= ri; ++dy) {
    for (int dx = -ri; dx <= ri; ++dx) {
      if (dx * dx + dy * dy <= r2) out.push_back({dx, dy});
    }
  }
  return out;
}

std::optional<HistogramDescriptor> histogramDescriptor(const GridLayer<Rgb8>& colors,
                                                       const GridLayer<std::uint8_t>& observed,
                                                       CellIndex centre,
                                                       const HistogramDescriptorParams& params) {
  if (colors.origin() != observed.origin() || colors.width() != observed.width() ||
      colors.height() != observed.height()) {
    throw std::invalid_argument(
        "histogramDescriptor: colors and observed layers cover "
        "different windows");
  }
  const std::vector<CellIndex> offsets = histogramDiscOffsets(params);
  return histogramDescriptor(centre, offsets, [&](CellIndex c) -> std::optional<Rgb8> {
    if (!observed.contains(c) || observed[c] == 0) return std::nullopt;
    return colors[c];
  });
}

}  // namespace haptic_exploration
