#pragma once
// Appearance descriptors of a map cell (paper Sec. 4.3 and 5.3):
//  - A^AB, eq. (10): CIE L*a*b* a* and b* of the cell colour, divided by kAbDescriptorScale.
//  - A^hist: the normalised 8-bin histogram of the colour prototypes (white, black, grey, blue,
//    green, red, brown, magenta) of the observed cells within r_hist = 0.15 m.
//
// Colour conversion: OpenCV's cv::cvtColor(COLOR_RGB2Lab) on 8-bit sRGB (D65). Its 8-bit output
// encodes L* as L*·255/100 and a*, b* offset by 128, so a* and b* come at 1-unit resolution
// (0.09 descriptor units at the scale below, 1/11 of the kernel length l_exp^2 = 1: negligible).
// Converting one pixel at a time through cv::Mat costs ~1 us, so conversions are cached in a
// process-wide table filled lazily in blocks of 16x16x16 colours (one cvtColor call of 4096
// pixels per block, 16 KiB per block, at most 64 MiB if every colour of the cube is seen; real
// scenes touch a few hundred blocks). The cache is thread-safe (lock-free block publication) and
// its values are exactly cvtColor's (tested).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/common/rgb8.hpp"

namespace haptic_exploration {

/// Divides a* and b* in A^AB. Why 11: the GP (eq. 19) with l_exp = 1 sees
/// k = exp(-|dA|), so two materials must be > ln(10) = 2.30 descriptor units apart for k < 0.1,
/// while one material under different lighting should stay well inside one unit. In a*b* the
/// indoor materials are 35-75 units apart (white wall (0, 0), brown wood (150,100,60) ->
/// (16, 31), purple fabric (110,50,140) -> (42, -39)). The sim's shading multiplies a colour by
/// ambient + diffuse |cos| = 0.75..1 (simcam's RgbdCameraParams defaults), which shrinks the
/// chroma: the closest pair becomes the darkest wood vs the wall at 27.3 units, and purple moves
/// by <= 12, wood by <= 8 units. So the scale must stay below 27.3 / 2.30 = 11.9 to separate
/// the materials under every lighting, and as large as possible to keep shades together:
/// 11 gives wood-wall k <= 0.084 and shaded purple k >= 0.33, shaded wood k >= 0.50.
/// test/learning/appearance_descriptor_test.cpp checks both sides.
constexpr double kAbDescriptorScale = 11.0;

/// CIE L*a*b* as cv::cvtColor's 8-bit output decodes: L* in [0, 100], a*, b* in [-128, 127].
struct LabColor {
  double L = 0.0;
  double a = 0.0;
  double b = 0.0;
};

/// Cached cv::cvtColor(COLOR_RGB2Lab) of an 8-bit colour, decoded (see LabColor).
LabColor labColor(Rgb8 rgb);

/// A^AB of eq. (10): (a*, b*) / kAbDescriptorScale.
Eigen::Vector2d abDescriptor(Rgb8 rgb);

enum class ColorPrototype : std::uint8_t {
  kWhite = 0,
  kBlack,
  kGrey,
  kBlue,
  kGreen,
  kRed,
  kBrown,
  kMagenta
};
constexpr int kColorPrototypeCount = 8;

/// The sRGB colour that defines each prototype: white (255,255,255), black (0,0,0),
/// grey (128,128,128), blue (0,0,255), green (0,128,0), red (255,0,0), brown (150,75,0),
/// magenta (255,0,255).
Rgb8 prototypeColor(ColorPrototype p);
const char* prototypeName(ColorPrototype p);

/// The prototype nearest to rgb in CIE L*a*b* (Euclidean, CIE76), where distances roughly
/// follow perceived colour differences (in RGB, dark green would be nearer black than green).
/// Cached with labColor; ties go to the lower enum value.
ColorPrototype nearestPrototype(Rgb8 rgb);

using HistogramDescriptor = Eigen::Matrix<double, kColorPrototypeCount, 1>;

struct HistogramDescriptorParams {
  double radius_m = 0.15;     ///< r_hist (Table 3: half the bumper width)
  double cell_size_m = 0.05;  ///< d_nu of the grid the colours come from
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of HistogramDescriptorParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, HistogramDescriptorParams& p) {
  v("radius_m", p.radius_m);
  v("cell_size_m", p.cell_size_m);
}

/// Offsets (dx, dy) of the cells whose centres lie within radius_m of the centre cell's centre
/// (29 cells at the defaults). @throw std::invalid_argument if params.validate() fails.
std::vector<CellIndex> histogramDiscOffsets(const HistogramDescriptorParams& params);

/// A^hist at centre from any colour source: color_at(CellIndex) -> std::optional<Rgb8>
/// (nullopt = not observed). Each observed cell of the disc votes for its nearest prototype;
/// the histogram is normalised by the number of observed cells (bins sum to 1). Returns nullopt
/// if no cell of the disc is observed.
template <class ColorAt>
std::optional<HistogramDescriptor> histogramDescriptor(CellIndex centre,
                                                       const std::vector<CellIndex>& disc_offsets,
                                                       ColorAt&& color_at) {
  HistogramDescriptor h = HistogramDescriptor::Zero();
  int observed = 0;
  for (const CellIndex d : disc_offsets) {
    const std::optional<Rgb8> c = color_at(CellIndex{centre.x + d.x, centre.y + d.y});
    if (!c) continue;
    h[static_cast<int>(nearestPrototype(*c))] += 1.0;
    ++observed;
  }
  if (observed == 0) return std::nullopt;
  return h / observed;
}

/// A^hist from a dense colour layer and an observed mask (non-zero = observed) over the same
/// window; cells outside the window count as unobserved.
/// @throw std::invalid_argument if the two layers' windows differ or params are invalid.
std::optional<HistogramDescriptor> histogramDescriptor(
    const GridLayer<Rgb8>& colors, const GridLayer<std::uint8_t>& observed, CellIndex centre,
    const HistogramDescriptorParams& params = {});

}  // namespace haptic_exploration
