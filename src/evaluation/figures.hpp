#pragma once
// PNG figures for the tools' reports, drawn with OpenCV so a headless run needs nothing else:
// line plots (explored area vs time, Fig. 11), stacked fractions, a histogram-over-time heat map
// (entropy evolution, Fig. 12), and colour-coded map layers (Fig. 3, 4, 7-9).

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace haptic_exploration::evaluation {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  cv::Scalar color_bgr{0, 0, 0};
};

struct PlotAxes {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 900;
  int height_px = 520;
  /// Fixed y range when y_max > y_min; otherwise fitted to the data (from 0 when all >= 0).
  double y_min = 0.0;
  double y_max = 0.0;
};

/// Line plot of each series over a shared x axis, with a legend.
cv::Mat renderLinePlot(const PlotAxes& axes, const std::vector<PlotSeries>& series);

/// Stacked area plot: series are drawn cumulatively from bottom to top (fractions that sum to 1).
cv::Mat renderStackedPlot(const PlotAxes& axes, const std::vector<PlotSeries>& series);

/// A heat map of one histogram per column (x = time, y = bin); `columns[i][j]` is the count of
/// bin j at time `times[i]`; each column is normalised to its own total.
cv::Mat renderHistogramEvolution(const PlotAxes& axes, const std::vector<double>& times,
                                 const std::vector<std::vector<double>>& columns, double bin_min,
                                 double bin_max);

struct LegendEntry {
  std::string label;
  cv::Vec3b color_bgr;
};

/// A top-down map image: `cell_color(col, row)` gives the BGR colour of cell (col, row) of a
/// width x height grid whose row 0 is the lowest y (drawn at the bottom, as a map is read).
cv::Mat renderMap(const std::string& title, int width_cells, int height_cells, double resolution_m,
                  const std::function<cv::Vec3b(int col, int row)>& cell_color,
                  const std::vector<LegendEntry>& legend, int pixels_per_cell = 4);

/// A continuous colour scale (blue -> green -> yellow -> red) for a value in [0, 1].
cv::Vec3b colorScale(double t);

/// Appends a horizontal colour bar with `min`/`max` labels under a map image.
cv::Mat withColorBar(const cv::Mat& image, const std::string& label, double min, double max);

/// Writes a PNG. @throw std::runtime_error naming the file if it cannot be written.
void writePng(const std::string& path, const cv::Mat& image);

}  // namespace haptic_exploration::evaluation
