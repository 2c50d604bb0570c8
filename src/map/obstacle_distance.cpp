#include "haptic_exploration/map/obstacle_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {

std::string ObstacleDistanceParams::validate() const {
  auto bad = [](const char* field, double v, const char* need) {
    std::ostringstream s;
    s << "ObstacleDistanceParams." << field << " = " << v << " must be " << need;
    return s.str();
  };
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0.0))
    return bad("robot_radius_m", robot_radius_m, "finite and >= 0");
  if (!(std::isfinite(penalty_weight) && penalty_weight >= 0.0))
    return bad("penalty_weight", penalty_weight, "finite and >= 0");
  if (!(std::isfinite(penalty_range_m) && penalty_range_m > 0.0))
    return bad("penalty_range_m", penalty_range_m, "finite and > 0");
  return {};
}

float obstaclePenalty(double distance_m, const ObstacleDistanceParams& params) {
  if (!(distance_m < params.penalty_range_m)) return 0.0f;  // also NaN and +inf
  const double u = 1.0 - std::max(distance_m, 0.0) / params.penalty_range_m;
  return static_cast<float>(params.penalty_weight * u * u);
}

ObstacleDistanceLayers computeObstacleDistance(const GridLayer<std::int8_t>& traversability,
                                               double cell_size_m,
                                               const ObstacleDistanceParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  if (!(std::isfinite(cell_size_m) && cell_size_m > 0.0)) {
    throw std::invalid_argument("computeObstacleDistance: cell_size_m = " +
                                std::to_string(cell_size_m) + " must be finite and > 0");
  }
  const CellIndex o = traversability.origin();
  const int w = traversability.width();
  const int h = traversability.height();
  ObstacleDistanceLayers out{GridLayer<float>(o, w, h), GridLayer<std::uint8_t>(o, w, h, 0),
                             GridLayer<float>(o, w, h)};
  if (traversability.empty()) return out;

  // distanceTransform measures, for every non-zero pixel, the distance to the nearest zero pixel.
  cv::Mat free_mask(h, w, CV_8UC1);
  bool any_obstacle = false;
  const auto& t = traversability.data();
  for (int y = 0; y < h; ++y) {
    auto* row = free_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const std::int8_t v = t[static_cast<std::size_t>(y) * w + x];
      const bool obstacle = v == kGeomObstacle || (params.unknown_is_obstacle && v == kGeomUnknown);
      row[x] = obstacle ? 0 : 255;
      any_obstacle = any_obstacle || obstacle;
    }
  }
  auto& dist = out.distance_m.data();
  if (!any_obstacle) {
    std::fill(dist.begin(), dist.end(), std::numeric_limits<float>::infinity());
    return out;  // too_close all 0, penalty all 0
  }
  cv::Mat dist_px;
  cv::distanceTransform(free_mask, dist_px, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const float scale = static_cast<float>(cell_size_m);
  const auto radius = static_cast<float>(params.robot_radius_m);
  auto& close = out.too_close.data();
  auto& penalty = out.penalty.data();
  for (int y = 0; y < h; ++y) {
    const float* row = dist_px.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const float d = row[x] * scale;
      dist[i] = d;
      close[i] = (d > 0.0f && d <= radius) ? 1 : 0;
      penalty[i] = obstaclePenalty(d, params);
    }
  }
  return out;
}

}  // namespace haptic_exploration
