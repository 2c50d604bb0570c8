#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace haptic_exploration::evaluation {
namespace {

constexpr int kMarginLeft = 80;
constexpr int kMarginRight = 190;  // room for the legend
constexpr int kMarginTop = 56;     // title, then the y-axis label below it
constexpr int kMarginBottom = 60;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(220, 220, 220);

std::string formatTick(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (a != 0.0 && (a >= 1e4 || a < 1e-2)) {
    std::snprintf(buf, sizeof buf, "%.1e", v);
  } else if (a >= 100.0 || std::abs(v - std::round(v)) < 1e-9) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f", v);
  }
  return buf;
}

void putText(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45,
             const cv::Scalar& color = kInk, int thickness = 1) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

/// Maps data coordinates to the plot rectangle and draws the frame, ticks and labels.
struct Frame {
  cv::Rect area;
  double x0, x1, y0, y1;

  cv::Point toPixel(double x, double y) const {
    const double u = (x1 > x0) ? (x - x0) / (x1 - x0) : 0.0;
    const double v = (y1 > y0) ? (y - y0) / (y1 - y0) : 0.0;
    return {area.x + static_cast<int>(std::lround(u * area.width)),
            area.y + area.height - static_cast<int>(std::lround(v * area.height))};
  }
};

Frame drawFrame(cv::Mat& img, const PlotAxes& axes, double x0, double x1, double y0, double y1) {
  Frame f{cv::Rect(kMarginLeft, kMarginTop, axes.width_px - kMarginLeft - kMarginRight,
                   axes.height_px - kMarginTop - kMarginBottom),
          x0, x1, y0, y1};
  constexpr int kTicks = 5;
  for (int i = 0; i <= kTicks; ++i) {
    const double xv = x0 + (x1 - x0) * i / kTicks;
    const double yv = y0 + (y1 - y0) * i / kTicks;
    const cv::Point px = f.toPixel(xv, y0);
    const cv::Point py = f.toPixel(x0, yv);
    cv::line(img, {px.x, f.area.y}, {px.x, f.area.y + f.area.height}, kGrid, 1);
    cv::line(img, {f.area.x, py.y}, {f.area.x + f.area.width, py.y}, kGrid, 1);
    putText(img, formatTick(xv), {px.x - 12, f.area.y + f.area.height + 18});
    putText(img, formatTick(yv), {8, py.y + 5});
  }
  cv::rectangle(img, f.area, kInk, 1);
  putText(img, axes.title, {kMarginLeft, 26}, 0.6, kInk, 1);
  putText(img, axes.x_label, {f.area.x + f.area.width / 2 - 40, axes.height_px - 18});
  putText(img, axes.y_label, {8, kMarginTop - 8});
  return f;
}

void drawLegend(cv::Mat& img, const PlotAxes& axes, const std::vector<PlotSeries>& series) {
  int y = kMarginTop + 10;
  const int x = axes.width_px - kMarginRight + 14;
  for (const auto& s : series) {
    cv::rectangle(img, cv::Rect(x, y - 9, 18, 10), s.color_bgr, cv::FILLED);
    putText(img, s.name, {x + 24, y});
    y += 20;
  }
}

void dataRange(const std::vector<PlotSeries>& series, double& x0, double& x1, double& y0,
               double& y1) {
  x0 = y0 = std::numeric_limits<double>::infinity();
  x1 = y1 = -std::numeric_limits<double>::infinity();
  for (const auto& s : series) {
    for (double v : s.x) {
      if (std::isfinite(v)) x0 = std::min(x0, v), x1 = std::max(x1, v);
    }
    for (double v : s.y) {
      if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
  }
  if (!std::isfinite(x0)) x0 = 0.0, x1 = 1.0;
  if (!std::isfinite(y0)) y0 = 0.0, y1 = 1.0;
  if (x1 <= x0) x1 = x0 + 1.0;
  if (y0 >= 0.0) y0 = 0.0;
  if (y1 <= y0) y1 = y0 + 1.0;
  y1 += 0.05 * (y1 - y0);
}

}  // namespace

cv::Mat renderLinePlot(const PlotAxes& axes, const std::vector<PlotSeries>& series) {
  cv::Mat img(axes.height_px, axes.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0, x1, y0, y1;
  dataRange(series, x0, x1, y0, y1);
  if (axes.y_max > axes.y_min) y0 = axes.y_min, y1 = axes.y_max;
  const Frame f = drawFrame(img, axes, x0, x1, y0, y1);
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    std::vector<cv::Point> pts;
    pts.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts.push_back(f.toPixel(s.x[i], s.y[i]));
    }
    if (pts.size() == 1) cv::circle(img, pts[0], 3, s.color_bgr, cv::FILLED, cv::LINE_AA);
    if (pts.size() >= 2) cv::polylines(img, pts, false, s.color_bgr, 2, cv::LINE_AA);
  }
  drawLegend(img, axes, series);
  return img;
}

cv::Mat renderStackedPlot(const PlotAxes& axes, const std::vector<PlotSeries>& series) {
  cv::Mat img(axes.height_px, axes.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0, x1, y0, y1;
  dataRange(series, x0, x1, y0, y1);
  if (axes.y_max > axes.y_min) {
    y0 = axes.y_min;
    y1 = axes.y_max;
  } else {
    y0 = 0.0;
    y1 = 1.0;
  }
  const Frame f = drawFrame(img, axes, x0, x1, y0, y1);
  if (!series.empty()) {
    const std::size_t n = series.front().x.size();
    std::vector<double> base(n, 0.0);
    for (const auto& s : series) {
      std::vector<cv::Point> polygon;
      for (std::size_t i = 0; i < n && i < s.y.size(); ++i) {
        polygon.push_back(f.toPixel(series.front().x[i], base[i] + s.y[i]));
      }
      for (std::size_t i = std::min(n, s.y.size()); i-- > 0;) {
        polygon.push_back(f.toPixel(series.front().x[i], base[i]));
      }
      if (polygon.size() >= 3) {
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{polygon}, s.color_bgr, cv::LINE_AA);
      }
      for (std::size_t i = 0; i < n && i < s.y.size(); ++i) base[i] += s.y[i];
    }
    cv::rectangle(img, f.area, kInk, 1);
  }
  drawLegend(img, axes, series);
  return img;
}

cv::Mat renderHistogramEvolution(const PlotAxes& axes, const std::vector<double>& times,
                                 const std::vector<std::vector<double>>& columns, double bin_min,
                                 double bin_max) {
  cv::Mat img(axes.height_px, axes.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const double t0 = times.empty() ? 0.0 : times.front();
  double t1 = times.empty() ? 1.0 : times.back();
  if (t1 <= t0) t1 = t0 + 1.0;
  const Frame f = drawFrame(img, axes, t0, t1, bin_min, bin_max);
  for (std::size_t i = 0; i < columns.size() && i < times.size(); ++i) {
    const auto& hist = columns[i];
    double total = 0.0;
    double peak = 0.0;
    for (double c : hist) total += c, peak = std::max(peak, c);
    if (total <= 0.0 || hist.empty()) continue;
    const double t_next = (i + 1 < times.size()) ? times[i + 1] : t1;
    const double bin = (bin_max - bin_min) / static_cast<double>(hist.size());
    for (std::size_t j = 0; j < hist.size(); ++j) {
      if (hist[j] <= 0.0) continue;
      const cv::Point a = f.toPixel(times[i], bin_min + bin * static_cast<double>(j + 1));
      const cv::Point b = f.toPixel(t_next, bin_min + bin * static_cast<double>(j));
      const cv::Vec3b c = colorScale(hist[j] / peak);
      cv::rectangle(img, cv::Rect(a, b), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    }
  }
  cv::rectangle(img, f.area, kInk, 1);
  putText(img, "colour: share of cells", {axes.width_px - kMarginRight + 14, kMarginTop + 10});
  return img;
}

cv::Vec3b colorScale(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise-linear blue -> cyan -> green -> yellow -> red, in BGR.
  static const double stops[5][3] = {
      {200, 60, 20}, {210, 200, 40}, {60, 190, 60}, {40, 220, 240}, {30, 30, 210}};
  const double s = t * 4.0;
  const int i = std::min(3, static_cast<int>(s));
  const double w = s - i;
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    out[k] = static_cast<unsigned char>(std::lround(stops[i][k] * (1.0 - w) + stops[i + 1][k] * w));
  }
  return out;
}

cv::Mat renderMap(const std::string& title, int width_cells, int height_cells, double resolution_m,
                  const std::function<cv::Vec3b(int col, int row)>& cell_color,
                  const std::vector<LegendEntry>& legend, int pixels_per_cell) {
  const int map_w = std::max(1, width_cells) * pixels_per_cell;
  const int map_h = std::max(1, height_cells) * pixels_per_cell;
  const int legend_h = 24 * static_cast<int>((legend.size() + 2) / 3);
  cv::Mat img(map_h + 40 + legend_h + 10, std::max(map_w + 20, 420), CV_8UC3,
              cv::Scalar(255, 255, 255));
  putText(img, title, {10, 24}, 0.55);
  const cv::Rect map_area(10, 34, map_w, map_h);
  for (int row = 0; row < height_cells; ++row) {
    for (int col = 0; col < width_cells; ++col) {
      const cv::Vec3b c = cell_color(col, row);
      const int py = map_area.y + (height_cells - 1 - row) * pixels_per_cell;
      const int px = map_area.x + col * pixels_per_cell;
      img(cv::Rect(px, py, pixels_per_cell, pixels_per_cell)).setTo(cv::Scalar(c[0], c[1], c[2]));
    }
  }
  cv::rectangle(img, map_area, kInk, 1);
  // A 1 m scale bar in the corner.
  const int bar = static_cast<int>(std::lround(pixels_per_cell / resolution_m));
  if (bar > 0 && bar < map_w) {
    const cv::Point a(map_area.x + 8, map_area.y + map_h - 8);
    cv::line(img, a, {a.x + bar, a.y}, kInk, 2);
    putText(img, "1 m", {a.x, a.y - 6}, 0.4);
  }
  int y = map_area.y + map_h + 22;
  int x = 10;
  // Columns as wide as the longest label, so "obstacle, passable" does not run into the next.
  int column = 140;
  for (const auto& e : legend) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline);
    column = std::max(column, text.width + 20 + 16);
  }
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const auto& e = legend[i];
    cv::rectangle(img, cv::Rect(x, y - 11, 14, 14),
                  cv::Scalar(e.color_bgr[0], e.color_bgr[1], e.color_bgr[2]), cv::FILLED);
    cv::rectangle(img, cv::Rect(x, y - 11, 14, 14), kInk, 1);
    putText(img, e.label, {x + 20, y}, 0.42);
    x += column;
    if ((i + 1) % 3 == 0) x = 10, y += 24;
  }
  return img;
}

cv::Mat withColorBar(const cv::Mat& image, const std::string& label, double min, double max) {
  cv::Mat out(image.rows + 50, image.cols, image.type(), cv::Scalar(255, 255, 255));
  image.copyTo(out(cv::Rect(0, 0, image.cols, image.rows)));
  const int x0 = 10;
  const int w = std::max(100, image.cols - 140);
  for (int i = 0; i < w; ++i) {
    const cv::Vec3b c = colorScale(static_cast<double>(i) / (w - 1));
    cv::line(out, {x0 + i, image.rows + 8}, {x0 + i, image.rows + 24},
             cv::Scalar(c[0], c[1], c[2]));
  }
  putText(out, formatTick(min), {x0, image.rows + 42}, 0.42);
  putText(out, formatTick(max), {x0 + w - 30, image.rows + 42}, 0.42);
  putText(out, label, {x0 + w / 2 - 40, image.rows + 42}, 0.42);
  return out;
}

void writePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace haptic_exploration::evaluation
