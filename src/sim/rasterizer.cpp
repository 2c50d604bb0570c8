#include "haptic_exploration/sim/rasterizer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace haptic_exploration::sim {
namespace {

// Sub-pixel precision of the snapped vertex positions. 8 bits keep the silhouette within
// 1/512 pixel of the exact one; with the coordinate clamp below, the edge functions need at most
// 2 * (29 + 29) bits and fit an int64 with room to spare.
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixel = std::int64_t{1} << kSubpixelBits;
// Projected coordinates are clamped to +-2^20 pixels. Only a vertex tens of metres to the side
// of a point that has just passed the near plane gets there; clamping it bends that triangle
// slightly, which is the usual guard-band compromise.
constexpr float kMaxAbsPixel = static_cast<float>(1 << 20);

enum Outcode : std::uint8_t {
  kNear = 1u << 0,
  kLeft = 1u << 1,
  kRight = 1u << 2,
  kTop = 1u << 3,
  kBottom = 1u << 4,
  kInvalid = 1u << 5,  // not finite (an exploded cloth node): the triangle is skipped
};

// floor(a / b) and ceil(a / b) for b > 0 (C++ division truncates toward zero).
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}
std::int64_t ceilDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a > 0) ? q + 1 : q;
}

Rgb8 shade(Rgb8 c, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& d,
           const RasterizerLight& light) {
  if (!light.enabled) return c;
  const Eigen::Vector3f n = (b - a).cross(d - a);
  const float norm = n.norm();
  // Two-sided Lambert: a cloth lit from behind is as bright as from the front.
  const float cos_angle = norm > 0.0f ? std::abs(n.dot(light.toward_light_optical)) / norm : 0.0f;
  const float k = light.ambient + light.diffuse * cos_angle;
  const auto scale = [k](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::min(255.0f, std::round(static_cast<float>(v) * k)));
  };
  return Rgb8{scale(c.r), scale(c.g), scale(c.b)};
}

}  // namespace

Rasterizer::Rasterizer(const CameraIntrinsics& intrinsics, float near_clip_m)
    : intrinsics_(intrinsics), near_clip_m_(near_clip_m) {
  const auto bad = [](const std::string& field, double value) {
    return std::invalid_argument("Rasterizer: " + field + " = " + std::to_string(value) +
                                 " is invalid");
  };
  if (intrinsics.width <= 0) throw bad("intrinsics.width", intrinsics.width);
  if (intrinsics.height <= 0) throw bad("intrinsics.height", intrinsics.height);
  if (!(intrinsics.fx > 0.0) || !std::isfinite(intrinsics.fx))
    throw bad("intrinsics.fx", intrinsics.fx);
  if (!(intrinsics.fy > 0.0) || !std::isfinite(intrinsics.fy))
    throw bad("intrinsics.fy", intrinsics.fy);
  if (!std::isfinite(intrinsics.cx)) throw bad("intrinsics.cx", intrinsics.cx);
  if (!std::isfinite(intrinsics.cy)) throw bad("intrinsics.cy", intrinsics.cy);
  if (!(near_clip_m >= kMinNearClipM) || !std::isfinite(near_clip_m)) {
    throw bad("near_clip_m", near_clip_m);
  }
  // Image extent: pixel centres 0..width-1, so edges at -0.5 and width-0.5; two pixels margin.
  const double margin_px = 2.0;
  min_x_over_z_ = static_cast<float>((-0.5 - margin_px - intrinsics.cx) / intrinsics.fx);
  max_x_over_z_ =
      static_cast<float>((intrinsics.width - 0.5 + margin_px - intrinsics.cx) / intrinsics.fx);
  min_y_over_z_ = static_cast<float>((-0.5 - margin_px - intrinsics.cy) / intrinsics.fy);
  max_y_over_z_ =
      static_cast<float>((intrinsics.height - 0.5 + margin_px - intrinsics.cy) / intrinsics.fy);
  const std::size_t n =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  inverse_depth_.assign(n, 0.0f);
  color_.assign(n, Rgb8{});
}

void Rasterizer::clear(Rgb8 background) {
  std::fill(inverse_depth_.begin(), inverse_depth_.end(), 0.0f);
  std::fill(color_.begin(), color_.end(), background);
  stats_ = RasterizerStats{};
}

Rasterizer::Vertex Rasterizer::makeVertex(const Eigen::Vector3f& p) const {
  Vertex v;
  v.p = p;
  const float z = p.z();
  // Side planes pass through the optical centre, so these half-space tests hold for any z
  // (a point behind the camera is outside at least one of them or the near plane).
  std::uint8_t code = 0;
  if (z < near_clip_m_) code |= kNear;
  if (p.x() < min_x_over_z_ * z) code |= kLeft;
  if (p.x() > max_x_over_z_ * z) code |= kRight;
  if (p.y() < min_y_over_z_ * z) code |= kTop;
  if (p.y() > max_y_over_z_ * z) code |= kBottom;
  if (!p.allFinite()) code = kInvalid;
  v.outcode = code;
  if (!(code & (kNear | kInvalid))) project(v);
  return v;
}

void Rasterizer::project(Vertex& v) const {
  const float inv_z = 1.0f / v.p.z();
  const float u = std::clamp(
      static_cast<float>(intrinsics_.fx) * v.p.x() * inv_z + static_cast<float>(intrinsics_.cx),
      -kMaxAbsPixel, kMaxAbsPixel);
  const float w = std::clamp(
      static_cast<float>(intrinsics_.fy) * v.p.y() * inv_z + static_cast<float>(intrinsics_.cy),
      -kMaxAbsPixel, kMaxAbsPixel);
  if (!std::isfinite(u) || !std::isfinite(w)) {  // NaN survives the clamp
    v.outcode |= kInvalid;
    return;
  }
  v.x = std::lround(u * static_cast<float>(kSubpixel));
  v.y = std::lround(w * static_cast<float>(kSubpixel));
  v.inv_z = inv_z;
}

void Rasterizer::drawMesh(const ColoredMesh& mesh, const Eigen::Isometry3f& T_optical_world,
                          const RasterizerLight& light) {
  const std::size_t num_vertices = static_cast<std::size_t>(mesh.vertices_world.cols());
  if (mesh.triangles.size() % 3 != 0) {
    throw std::invalid_argument("Rasterizer::drawMesh: triangles.size() = " +
                                std::to_string(mesh.triangles.size()) + " is not a multiple of 3");
  }
  const std::size_t num_triangles = mesh.triangles.size() / 3;
  if (mesh.triangle_colors.size() != num_triangles) {
    throw std::invalid_argument("Rasterizer::drawMesh: triangle_colors.size() = " +
                                std::to_string(mesh.triangle_colors.size()) + " but there are " +
                                std::to_string(num_triangles) + " triangles");
  }
  for (const int index : mesh.triangles) {
    if (index < 0 || static_cast<std::size_t>(index) >= num_vertices) {
      throw std::invalid_argument("Rasterizer::drawMesh: triangles holds vertex index " +
                                  std::to_string(index) + " outside [0, " +
                                  std::to_string(num_vertices) + ")");
    }
  }

  vertices_.resize(num_vertices);
  const Eigen::Matrix3f R = T_optical_world.linear();
  const Eigen::Vector3f t = T_optical_world.translation();
  for (std::size_t i = 0; i < num_vertices; ++i) {
    vertices_[i] = makeVertex(R * mesh.vertices_world.col(static_cast<Eigen::Index>(i)) + t);
  }
  const int* tri = mesh.triangles.data();
  for (std::size_t k = 0; k < num_triangles; ++k, tri += 3) {
    const Vertex& a = vertices_[static_cast<std::size_t>(tri[0])];
    const Vertex& b = vertices_[static_cast<std::size_t>(tri[1])];
    const Vertex& c = vertices_[static_cast<std::size_t>(tri[2])];
    ++stats_.triangles;
    if (a.outcode & b.outcode & c.outcode) {
      ++stats_.culled;
      continue;
    }
    drawTriangle(a, b, c, shade(mesh.triangle_colors[k], a.p, b.p, c.p, light));
  }
}

void Rasterizer::drawTriangle(const Eigen::Vector3f& a_optical, const Eigen::Vector3f& b_optical,
                              const Eigen::Vector3f& c_optical, Rgb8 color) {
  const Vertex a = makeVertex(a_optical);
  const Vertex b = makeVertex(b_optical);
  const Vertex c = makeVertex(c_optical);
  ++stats_.triangles;
  if (a.outcode & b.outcode & c.outcode) {
    ++stats_.culled;
    return;
  }
  drawTriangle(a, b, c, color);
}

void Rasterizer::drawTriangle(const Vertex& a, const Vertex& b, const Vertex& c, Rgb8 color) {
  if ((a.outcode | b.outcode | c.outcode) & kInvalid) {
    ++stats_.invalid;
    return;
  }
  // 1/z over the image, exactly: with the triangle's plane n . p = d and the pixel ray
  // r(u, v) = ((u - cx) / fx, (v - cy) / fy, 1), the point seen is p = z r, so
  // 1/z = n . r(u, v) / d, affine in (u, v). Taking it from the 3D plane rather than from the
  // snapped 2D vertices keeps depth exact at every pixel centre (snapping moves only the
  // silhouette, by <= 1/512 px), and near-plane clipping cannot perturb it.
  const Eigen::Vector3d pa = a.p.cast<double>();
  const Eigen::Vector3d n = (b.p.cast<double>() - pa).cross(c.p.cast<double>() - pa);
  const double d = n.dot(pa);
  if (!(std::abs(d) > 0.0)) return;  // plane through the optical centre: seen edge-on
  InverseDepthPlane plane;
  plane.du = n.x() / (intrinsics_.fx * d);
  plane.dv = n.y() / (intrinsics_.fy * d);
  plane.c =
      (n.z() - n.x() * intrinsics_.cx / intrinsics_.fx - n.y() * intrinsics_.cy / intrinsics_.fy) /
      d;
  if ((a.outcode | b.outcode | c.outcode) & kNear) {
    ++stats_.clipped;
    clipAndDraw(a, b, c, color, plane);
  } else {
    fill(a, b, c, color, plane);
  }
}

void Rasterizer::clipAndDraw(const Vertex& a, const Vertex& b, const Vertex& c, Rgb8 color,
                             const InverseDepthPlane& plane) {
  // Sutherland-Hodgman against z >= near: a triangle becomes a triangle or a quad.
  const Vertex* in[3] = {&a, &b, &c};
  Vertex poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vertex& p = *in[i];
    const Vertex& q = *in[(i + 1) % 3];
    const bool p_in = !(p.outcode & kNear);
    const bool q_in = !(q.outcode & kNear);
    if (p_in) poly[n++] = p;
    if (p_in != q_in) {
      // Always interpolate from the inside vertex to the outside one, so that the neighbour
      // sharing this edge computes the bit-identical point (no crack along clipped edges).
      const Eigen::Vector3f& pi = p_in ? p.p : q.p;
      const Eigen::Vector3f& po = p_in ? q.p : p.p;
      const float s = (near_clip_m_ - pi.z()) / (po.z() - pi.z());
      Vertex v;
      v.p = pi + s * (po - pi);
      v.p.z() = near_clip_m_;
      project(v);
      if (v.outcode & kInvalid) {
        ++stats_.invalid;
        return;
      }
      poly[n++] = v;
    }
  }
  assert(n == 0 || n == 3 || n == 4);
  for (int i = 1; i + 1 < n; ++i) fill(poly[0], poly[i], poly[i + 1], color, plane);
}

void Rasterizer::fill(const Vertex& a_in, const Vertex& b_in, const Vertex& c_in, Rgb8 color,
                      const InverseDepthPlane& plane) {
  const Vertex* a = &a_in;
  const Vertex* b = &b_in;
  const Vertex* c = &c_in;
  std::int64_t area = (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);
  if (area == 0) return;  // degenerate (or sub-1/256-pixel) triangle: covers no pixel centre
  if (area < 0) {         // two-sided: bring every triangle to the same winding
    std::swap(b, c);
    area = -area;
  }
  const int width = intrinsics_.width;
  const int height = intrinsics_.height;
  const std::int64_t min_x = std::min({a->x, b->x, c->x});
  const std::int64_t max_x = std::max({a->x, b->x, c->x});
  const std::int64_t min_y = std::min({a->y, b->y, c->y});
  const std::int64_t max_y = std::max({a->y, b->y, c->y});
  const int x0 = static_cast<int>(std::max<std::int64_t>(0, ceilDiv(min_x, kSubpixel)));
  const int x1 = static_cast<int>(std::min<std::int64_t>(width - 1, floorDiv(max_x, kSubpixel)));
  const int y0 = static_cast<int>(std::max<std::int64_t>(0, ceilDiv(min_y, kSubpixel)));
  const int y1 = static_cast<int>(std::min<std::int64_t>(height - 1, floorDiv(max_y, kSubpixel)));
  if (x0 > x1 || y0 > y1) return;
  ++stats_.rasterized;

  // Edge i is opposite vertex i: E_i(P) = dx * (P.y - p.y) - dy * (P.x - p.x) for the edge p -> q,
  // positive inside. E_0 / area is the barycentric weight of a, and so on.
  const Vertex* from[3] = {b, c, a};
  const Vertex* to[3] = {c, a, b};
  std::int64_t e_row[3];   // E_i at (x0, row)
  std::int64_t step_x[3];  // E_i increment per pixel to the right
  std::int64_t step_y[3];  // E_i increment per row down
  std::int64_t thresh[3];  // pixel inside iff E_i >= thresh_i
  double inv_step_x[3];
  const std::int64_t px0 = std::int64_t{x0} * kSubpixel;
  const std::int64_t py0 = std::int64_t{y0} * kSubpixel;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t dx = to[i]->x - from[i]->x;
    const std::int64_t dy = to[i]->y - from[i]->y;
    e_row[i] = dx * (py0 - from[i]->y) - dy * (px0 - from[i]->x);
    step_x[i] = -dy * kSubpixel;
    step_y[i] = dx * kSubpixel;
    // Tie-break for pixel centres exactly on an edge (E = 0): the two triangles sharing an edge
    // run along it in opposite directions, so exactly one of them owns it.
    const bool owns_edge = dy > 0 || (dy == 0 && dx < 0);
    thresh[i] = owns_edge ? 0 : 1;
    inv_step_x[i] = step_x[i] != 0 ? 1.0 / static_cast<double>(step_x[i]) : 0.0;
  }

  // Nearer than the near plane cannot be (pixel centres just outside a clipped edge would
  // extrapolate there).
  const float iz_max = 1.0f / near_clip_m_;
  const double iz_origin = plane.du * x0 + plane.dv * y0 + plane.c;

  const int span_max = x1 - x0;
  const auto inside = [&](int k) {
    for (int i = 0; i < 3; ++i) {
      if (e_row[i] + step_x[i] * k < thresh[i]) return false;
    }
    return true;
  };
  for (int y = y0; y <= y1; ++y) {
    // The pixels of a row inside a triangle form one interval. Bound it from the three edges in
    // floating point (off by at most one pixel, always outward), then settle both ends with the
    // exact integer test.
    int lo = 0;
    int hi = span_max;
    bool empty = false;
    for (int i = 0; i < 3 && !empty; ++i) {
      if (step_x[i] == 0) {
        empty = e_row[i] < thresh[i];
        continue;
      }
      const double root = std::clamp(static_cast<double>(thresh[i] - e_row[i]) * inv_step_x[i],
                                     -2.0, static_cast<double>(span_max) + 2.0);
      if (step_x[i] > 0) {
        lo = std::max(lo, static_cast<int>(std::floor(root)));
      } else {
        hi = std::min(hi, static_cast<int>(std::ceil(root)));
      }
    }
    if (!empty) {
      while (lo <= hi && !inside(lo)) ++lo;
      while (hi >= lo && !inside(hi)) --hi;
      if (lo <= hi) {
        const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                static_cast<std::size_t>(x0);
        float* z_row = inverse_depth_.data() + row;
        Rgb8* c_row = color_.data() + row;
        const double iz_row = iz_origin + static_cast<double>(y - y0) * plane.dv;
        const float iz_lo = static_cast<float>(iz_row + lo * plane.du);
        const float iz_step = static_cast<float>(plane.du);
        for (int k = lo; k <= hi; ++k) {
          const float z_inv = std::min(iz_max, iz_lo + static_cast<float>(k - lo) * iz_step);
          if (z_inv > z_row[k]) {
            z_row[k] = z_inv;
            c_row[k] = color;
          }
        }
      }
    }
    for (int i = 0; i < 3; ++i) e_row[i] += step_y[i];
  }
}

}  // namespace haptic_exploration::sim
