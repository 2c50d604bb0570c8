// Fuzzes the camera path below the ROS conversions: what fromPointCloud2 (nodes/conversions.cpp)
// and the aligned depth image (nodes/camera_input.cpp -> projectDepthImage) hand to the core,
// then ElevationMap::integrate with carving on every cloud. The first byte selects the source:
// odd, a cloud of arbitrary float points (NaN and Inf included, as fromPointCloud2 keeps them);
// even, a depth image of up to 32 x 32 pixels with arbitrary intrinsics, back-projected by
// projectDepthImage. Then the sensor pose (translation, quaternion) and the stamp; the points or
// depths fill the rest. Refusals must be std::invalid_argument.

#include <Eigen/Geometry>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/common/depth_projection.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

using namespace haptic_exploration;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput input(data, size);
  const auto mode = input.take<std::uint8_t>();
  ColoredPointCloud cloud;
  if ((mode & 1U) != 0) {
    const Eigen::Index n = static_cast<Eigen::Index>(input.take<std::uint8_t>());
    cloud.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) cloud.points(k, i) = input.take<float>();
      cloud.colors[static_cast<std::size_t>(i)] = Rgb8{static_cast<std::uint8_t>(i), 0, 0};
    }
  } else {
    CameraIntrinsics intrinsics;
    intrinsics.width = input.take<std::uint8_t>() % 33;
    intrinsics.height = input.take<std::uint8_t>() % 33;
    intrinsics.fx = input.take<float>();
    intrinsics.fy = input.take<float>();
    intrinsics.cx = input.take<float>();
    intrinsics.cy = input.take<float>();
    const auto pixels = static_cast<std::size_t>(intrinsics.width * intrinsics.height);
    std::vector<float> depth(pixels);
    std::vector<Rgb8> color(pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
      depth[i] = input.take<float>();
      color[i] = Rgb8{0, static_cast<std::uint8_t>(i), 0};
    }
    try {
      projectDepthImage(intrinsics, depth, color, cloud);
    } catch (const std::invalid_argument&) {
      return 0;
    }
  }
  // One take a statement: the evaluation order of function arguments is unspecified.
  double pose[7];
  for (double& v : pose) v = input.take<float>();
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  T_map_sensor.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  Eigen::Quaterniond q(pose[3], pose[4], pose[5], pose[6]);
  if (q.norm() > 1e-6) T_map_sensor.linear() = q.normalized().toRotationMatrix();
  const double stamp_s = input.take<double>();

  ElevationMapParams params;
  params.carving_every_n_clouds = 1;
  ElevationMap map(params);
  for (int k = 0; k < 2; ++k) {
    try {
      map.integrate(T_map_sensor, cloud, stamp_s + 0.1 * k);
    } catch (const std::invalid_argument&) {
      return 0;
    }
  }
  CellIndex min, max;
  if (map.bounds(min, max)) {
    // The layers the explorer reads: refused (std::invalid_argument) beyond their size limit.
    try {
      map.elevationLayer(min, max);
    } catch (const std::invalid_argument&) {
    }
  }
  return 0;
}
