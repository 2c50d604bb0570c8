#include "image_conversions.hpp"

#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace haptic_exploration::nodes {
namespace enc = sensor_msgs::image_encodings;
namespace {

void requireSize(std::size_t n, int width, int height, const char* what) {
  if (width < 0 || height < 0 ||
      n != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(n) + " pixels for " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
}

sensor_msgs::Image makeImage(int width, int height, const std::string& encoding,
                             std::uint32_t bytes_per_pixel, const std_msgs::Header& header) {
  sensor_msgs::Image msg;
  msg.header = header;
  msg.width = static_cast<std::uint32_t>(width);
  msg.height = static_cast<std::uint32_t>(height);
  msg.encoding = encoding;
  msg.is_bigendian = false;
  msg.step = msg.width * bytes_per_pixel;
  msg.data.resize(std::size_t{msg.step} * msg.height);
  return msg;
}

void requireImageData(const sensor_msgs::Image& msg, std::uint32_t bytes_per_pixel) {
  if (msg.step < msg.width * bytes_per_pixel ||
      msg.data.size() < std::size_t{msg.step} * msg.height) {
    throw std::invalid_argument("Image '" + msg.encoding + "': step " + std::to_string(msg.step) +
                                " or data size " + std::to_string(msg.data.size()) +
                                " too small for " + std::to_string(msg.width) + " x " +
                                std::to_string(msg.height));
  }
  if (msg.is_bigendian && bytes_per_pixel > 1 && bytes_per_pixel != 3) {
    throw std::invalid_argument("Image is_bigendian: only little-endian depth is read");
  }
}

}  // namespace

sensor_msgs::Image toColorImage(const std::vector<Rgb8>& color, int width, int height,
                                const std_msgs::Header& header) {
  requireSize(color.size(), width, height, "toColorImage");
  auto msg = makeImage(width, height, enc::RGB8, 3, header);
  static_assert(sizeof(Rgb8) == 3, "Rgb8 is three packed bytes");
  if (!color.empty()) std::memcpy(msg.data.data(), color.data(), msg.data.size());
  return msg;
}

std::vector<Rgb8> fromColorImage(const sensor_msgs::Image& msg) {
  const bool rgb = msg.encoding == enc::RGB8;
  if (!rgb && msg.encoding != enc::BGR8) {
    throw std::invalid_argument("fromColorImage: encoding must be rgb8 or bgr8, got '" +
                                msg.encoding + "'");
  }
  requireImageData(msg, 3);
  std::vector<Rgb8> color(std::size_t{msg.width} * msg.height);
  for (std::uint32_t v = 0; v < msg.height; ++v) {
    const std::uint8_t* row = msg.data.data() + std::size_t{v} * msg.step;
    for (std::uint32_t u = 0; u < msg.width; ++u) {
      const std::uint8_t* p = row + 3 * u;
      color[std::size_t{v} * msg.width + u] = rgb ? Rgb8{p[0], p[1], p[2]} : Rgb8{p[2], p[1], p[0]};
    }
  }
  return color;
}

sensor_msgs::Image toDepthImage(const std::vector<float>& depth_m, int width, int height,
                                const std_msgs::Header& header) {
  requireSize(depth_m.size(), width, height, "toDepthImage");
  auto msg = makeImage(width, height, enc::TYPE_16UC1, 2, header);
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    const std::uint16_t mm =
        std::isfinite(d) && d > 0.0f
            ? static_cast<std::uint16_t>(std::min(65535.0f, std::round(d * 1000.0f)))
            : std::uint16_t{0};
    std::memcpy(msg.data.data() + 2 * i, &mm, 2);
  }
  return msg;
}

std::vector<float> fromDepthImage(const sensor_msgs::Image& msg) {
  const bool mm = msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16;
  if (!mm && msg.encoding != enc::TYPE_32FC1) {
    throw std::invalid_argument("fromDepthImage: encoding must be 16UC1 or 32FC1, got '" +
                                msg.encoding + "'");
  }
  requireImageData(msg, mm ? 2 : 4);
  std::vector<float> depth(std::size_t{msg.width} * msg.height);
  for (std::uint32_t v = 0; v < msg.height; ++v) {
    const std::uint8_t* row = msg.data.data() + std::size_t{v} * msg.step;
    for (std::uint32_t u = 0; u < msg.width; ++u) {
      float d = 0.0f;
      if (mm) {
        std::uint16_t raw = 0;
        std::memcpy(&raw, row + 2 * u, 2);
        d = raw * 0.001f;
      } else {
        std::memcpy(&d, row + 4 * u, 4);
        if (!std::isfinite(d)) d = 0.0f;
      }
      depth[std::size_t{v} * msg.width + u] = d;
    }
  }
  return depth;
}

sensor_msgs::CameraInfo toCameraInfo(const CameraIntrinsics& intrinsics,
                                     const std_msgs::Header& header) {
  sensor_msgs::CameraInfo msg;
  msg.header = header;
  msg.width = static_cast<std::uint32_t>(intrinsics.width);
  msg.height = static_cast<std::uint32_t>(intrinsics.height);
  msg.distortion_model = "plumb_bob";
  msg.D.assign(5, 0.0);
  msg.K = {intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0};
  msg.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  msg.P = {intrinsics.fx, 0.0, intrinsics.cx, 0.0, 0.0, intrinsics.fy,
           intrinsics.cy, 0.0, 0.0,           0.0, 1.0, 0.0};
  return msg;
}

CameraIntrinsics fromCameraInfo(const sensor_msgs::CameraInfo& msg) {
  if (!(msg.K[0] > 0.0) || !(msg.K[4] > 0.0)) {
    throw std::invalid_argument("fromCameraInfo: K has a non-positive focal length");
  }
  CameraIntrinsics intrinsics;
  intrinsics.width = static_cast<int>(msg.width);
  intrinsics.height = static_cast<int>(msg.height);
  intrinsics.fx = msg.K[0];
  intrinsics.fy = msg.K[4];
  intrinsics.cx = msg.K[2];
  intrinsics.cy = msg.K[5];
  return intrinsics;
}

}  // namespace haptic_exploration::nodes
