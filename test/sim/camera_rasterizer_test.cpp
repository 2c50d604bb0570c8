// Geometry of the z-buffer rasteriser behind the simulated RGB-D camera: fill rule, clipping,
// culling and perspective-correct depth, checked against analytic values and a brute-force
// per-pixel ray caster written here independently of the rasteriser.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/sim/rasterizer.hpp"

namespace haptic_exploration::sim {
namespace {

CameraIntrinsics smallIntrinsics(int width = 64, int height = 48) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  // 87 x 58 deg like the D435.
  k.fx = 0.5 * width / std::tan(0.5 * 87.0 * M_PI / 180.0);
  k.fy = 0.5 * height / std::tan(0.5 * 58.0 * M_PI / 180.0);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Eigen::Vector3f rayThroughPixel(const CameraIntrinsics& k, int u, int v) {
  return Eigen::Vector3f(static_cast<float>((u - k.cx) / k.fx),
                         static_cast<float>((v - k.cy) / k.fy), 1.0f);
}

Rgb8 idColor(std::size_t id) {
  // Distinct colours for up to 2^24 - 1 triangles; (0, 0, 0) is the background.
  const std::size_t c = id + 1;
  return Rgb8{static_cast<std::uint8_t>(c & 0xff), static_cast<std::uint8_t>((c >> 8) & 0xff),
              static_cast<std::uint8_t>((c >> 16) & 0xff)};
}

// Moller-Trumbore ray/triangle intersection in double: distance t along dir, or +inf.
double rayTriangle(const Eigen::Vector3d& dir, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d s = -a;  // ray origin is the optical centre
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return std::numeric_limits<double>::infinity();
  const double t = e2.dot(q) / det;
  return t > 0.0 ? t : std::numeric_limits<double>::infinity();
}

struct Triangle {
  Eigen::Vector3f a, b, c;
};

// Reference: id of the nearest triangle per pixel centre with z >= near (-1 = none), and its z.
void rayCast(const CameraIntrinsics& k, float near, const std::vector<Triangle>& tris,
             std::vector<int>& id, std::vector<double>& depth, double du = 0.0, double dv = 0.0) {
  id.assign(static_cast<std::size_t>(k.width * k.height), -1);
  depth.assign(id.size(), 0.0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d dir((u + du - k.cx) / k.fx, (v + dv - k.cy) / k.fy, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int best_id = -1;
      for (std::size_t i = 0; i < tris.size(); ++i) {
        const double t = rayTriangle(dir, tris[i].a.cast<double>(), tris[i].b.cast<double>(),
                                     tris[i].c.cast<double>());
        if (t < best && t * dir.z() >= near) {  // dir.z() = 1: t is z
          best = t;
          best_id = static_cast<int>(i);
        }
      }
      id[static_cast<std::size_t>(v * k.width + u)] = best_id;
      depth[static_cast<std::size_t>(v * k.width + u)] = best_id >= 0 ? best : 0.0;
    }
  }
}

TEST(Rasterizer, InvalidIntrinsicsThrowNamingTheField) {
  const auto message = [](CameraIntrinsics k, float near) {
    try {
      Rasterizer r(k, near);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CameraIntrinsics k = smallIntrinsics();
  k.width = 0;
  EXPECT_NE(message(k, 0.01f).find("width"), std::string::npos);
  k = smallIntrinsics();
  k.fy = -1.0;
  EXPECT_NE(message(k, 0.01f).find("fy"), std::string::npos);
  k = smallIntrinsics();
  k.cx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(k, 0.01f).find("cx"), std::string::npos);
  EXPECT_NE(message(smallIntrinsics(), 0.0f).find("near_clip_m"), std::string::npos);
  EXPECT_TRUE(message(smallIntrinsics(), 0.01f).empty());
}

TEST(Rasterizer, MalformedMeshThrowsNamingTheField) {
  Rasterizer r(smallIntrinsics(), 0.01f);
  ColoredMesh mesh;
  mesh.vertices_world = Eigen::Matrix3Xf::Zero(3, 3);
  mesh.triangles = {0, 1};
  mesh.triangle_colors = {Rgb8{}};
  const Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  const auto message = [&] {
    try {
      r.drawMesh(mesh, T, RasterizerLight{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message().find("triangles"), std::string::npos);
  mesh.triangles = {0, 1, 2};
  mesh.triangle_colors = {};
  EXPECT_NE(message().find("triangle_colors"), std::string::npos);
  mesh.triangle_colors = {Rgb8{}};
  mesh.triangles = {0, 1, 3};
  EXPECT_NE(message().find("index 3"), std::string::npos);
  mesh.triangles = {0, 1, 2};
  EXPECT_TRUE(message().empty());
}

TEST(Rasterizer, ObliqueTriangleDepthIsPerspectiveCorrect) {
  const CameraIntrinsics k = smallIntrinsics();
  Rasterizer r(k, 0.01f);
  r.clear(Rgb8{});
  // A large triangle on the plane n . p = d, strongly tilted (z from ~0.8 m to ~5 m across the
  // image), so linear interpolation of z instead of 1/z would be off by decimetres.
  const Eigen::Vector3f n = Eigen::Vector3f(0.6f, 0.3f, -1.0f).normalized();
  const float d = 2.0f * n.z();  // plane through (0, 0, 2)
  const auto onPlane = [&](float x, float y) {
    const float z = (d - n.x() * x - n.y() * y) / n.z();
    return Eigen::Vector3f(x, y, z);
  };
  r.drawTriangle(onPlane(-30.f, -30.f), onPlane(30.f, -30.f), onPlane(0.f, 40.f), Rgb8{255, 0, 0});
  std::size_t checked = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float iz = r.inverseDepth()[static_cast<std::size_t>(v * k.width + u)];
      const Eigen::Vector3d ray = rayThroughPixel(k, u, v).cast<double>();
      const double z_true = d / n.cast<double>().dot(ray);  // ray(z = 1) scaled to the plane
      if (z_true <= 0.01) {
        EXPECT_EQ(iz, 0.0f);
        continue;
      }
      ASSERT_GT(iz, 0.0f) << "pixel " << u << "," << v;
      EXPECT_NEAR(1.0 / iz, z_true, 1e-5 * z_true * z_true + 1e-6) << "pixel " << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, static_cast<std::size_t>(k.width * k.height / 2));
}

TEST(Rasterizer, TessellatedPlaneHasNoCracksAndNoDoubleHits) {
  // A grid of triangles whose vertices sit exactly on pixel centres and on their midpoints, the
  // worst case for a fill rule: many pixel centres lie exactly on shared edges. Every pixel centre
  // inside the union must be covered by exactly one triangle.
  const CameraIntrinsics k = smallIntrinsics();
  const float z = 1.5f;
  const auto at = [&](double u, double v) {
    return Eigen::Vector3f(static_cast<float>((u - k.cx) / k.fx * z),
                           static_cast<float>((v - k.cy) / k.fy * z), z);
  };
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> jitter(-2, 2);
  const int nu = 9, nv = 7;
  std::vector<std::vector<Eigen::Vector3f>> grid(nu, std::vector<Eigen::Vector3f>(nv));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const bool border = i == 0 || j == 0 || i == nu - 1 || j == nv - 1;
      const double u = 4.0 + 7.0 * i + (border ? 0 : 0.5 * jitter(rng));
      const double v = 3.0 + 7.0 * j + (border ? 0 : 0.5 * jitter(rng));
      grid[i][j] = at(u, v);
    }
  }
  std::vector<Triangle> tris;
  for (int i = 0; i + 1 < nu; ++i) {
    for (int j = 0; j + 1 < nv; ++j) {
      tris.push_back({grid[i][j], grid[i + 1][j], grid[i + 1][j + 1]});
      tris.push_back({grid[i][j], grid[i + 1][j + 1], grid[i][j + 1]});
    }
  }
  std::vector<int> coverage(static_cast<std::size_t>(k.width * k.height), 0);
  Rasterizer r(k, 0.01f);
  for (const Triangle& t : tris) {
    r.clear(Rgb8{});
    r.drawTriangle(t.a, t.b, t.c, Rgb8{1, 1, 1});
    for (std::size_t p = 0; p < coverage.size(); ++p) coverage[p] += r.inverseDepth()[p] > 0.0f;
  }
  // The union is the rectangle u in [4, 60], v in [3, 45] (border vertices are not jittered);
  // its own border pixels belong to the outer edges' tie-break, so check the strict interior.
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const int c = coverage[static_cast<std::size_t>(v * k.width + u)];
      if (u > 4 && u < 60 && v > 3 && v < 45) {
        EXPECT_EQ(c, 1) << "pixel " << u << "," << v;
      } else if (u < 4 || u > 60 || v < 3 || v > 45) {
        EXPECT_EQ(c, 0) << "pixel " << u << "," << v;
      } else {
        EXPECT_LE(c, 1) << "pixel " << u << "," << v;
      }
    }
  }
}

TEST(Rasterizer, TriangleCrossingTheNearPlaneIsClippedNotDropped) {
  const CameraIntrinsics k = smallIntrinsics();
  Rasterizer r(k, 0.05f);
  r.clear(Rgb8{});
  // A floor 0.3 m below the camera from 2 m behind it to 20 m ahead: both vertices behind the
  // camera are outside the near plane, yet the floor must fill the lower half of the image.
  const std::vector<Triangle> tris = {
      {{-20.f, 0.3f, -2.f}, {20.f, 0.3f, -2.f}, {20.f, 0.3f, 20.f}},
      {{-20.f, 0.3f, -2.f}, {20.f, 0.3f, 20.f}, {-20.f, 0.3f, 20.f}}};
  for (const Triangle& t : tris) r.drawTriangle(t.a, t.b, t.c, Rgb8{0, 255, 0});
  EXPECT_EQ(r.stats().clipped, 2u);
  EXPECT_EQ(r.stats().culled, 0u);
  std::vector<int> id;
  std::vector<double> depth;
  rayCast(k, 0.05f, tris, id, depth);
  std::size_t floor_pixels = 0;
  for (std::size_t p = 0; p < id.size(); ++p) {
    if (id[p] < 0) {
      EXPECT_EQ(r.inverseDepth()[p], 0.0f);
      continue;
    }
    ++floor_pixels;
    ASSERT_GT(r.inverseDepth()[p], 0.0f) << "pixel " << p;
    EXPECT_NEAR(1.0 / r.inverseDepth()[p], depth[p], 1e-5 * depth[p] * depth[p] + 1e-6);
    EXPECT_EQ(r.color()[p], (Rgb8{0, 255, 0}));
  }
  EXPECT_GT(floor_pixels, static_cast<std::size_t>(k.width * k.height / 3));
}

TEST(Rasterizer, CullsTrianglesOutsideOnePlaneOnly) {
  const CameraIntrinsics k = smallIntrinsics();
  Rasterizer r(k, 0.01f);
  r.clear(Rgb8{});
  r.drawTriangle({0.f, 0.f, -1.f}, {1.f, 0.f, -1.f}, {0.f, 1.f, -1.f}, Rgb8{9, 9, 9});  // behind
  r.drawTriangle({-9.f, 0.f, 1.f}, {-8.f, 0.f, 1.f}, {-9.f, 1.f, 2.f}, Rgb8{9, 9, 9});  // far left
  EXPECT_EQ(r.stats().culled, 2u);
  // A triangle whose three vertices are all outside the frustum, each beyond a different plane,
  // while it covers the whole view: must not be culled.
  r.drawTriangle({-50.f, -50.f, 3.f}, {50.f, -50.f, 3.f}, {0.f, 80.f, 3.f}, Rgb8{7, 7, 7});
  EXPECT_EQ(r.stats().culled, 2u);
  for (std::size_t p = 0; p < r.color().size(); ++p) {
    ASSERT_EQ(r.color()[p], (Rgb8{7, 7, 7}));
    ASSERT_NEAR(r.inverseDepth()[p], 1.0f / 3.0f, 1e-6f);
  }
}

TEST(Rasterizer, FrustumCullingNeverDropsAVisibleTriangle) {
  // Random triangle soups around and behind the camera, many straddling the frustum planes and
  // the near plane, against the brute-force ray caster. A pixel is "robust" when rays 0.01 px
  // away in each direction see the same triangle (its centre is not within snapping distance,
  // 1/512 px, of any edge). On every robust pixel the rasteriser must show the reference's
  // triangle and depth, and every triangle that owns a robust pixel must appear.
  const CameraIntrinsics k = smallIntrinsics(80, 60);
  const float near = 0.05f;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> centre_xy(-2.5f, 2.5f);
  std::uniform_real_distribution<float> centre_z(-1.f, 5.f);
  std::uniform_real_distribution<float> offset(-1.5f, 1.5f);
  std::size_t total_culled = 0, total_clipped = 0, robust_pixels = 0, fragile_pixels = 0;
  std::size_t visible_triangles = 0;
  for (int scene = 0; scene < 12; ++scene) {
    std::vector<Triangle> tris;
    for (int i = 0; i < 60; ++i) {
      const Eigen::Vector3f c(centre_xy(rng), centre_xy(rng), centre_z(rng));
      tris.push_back({c + Eigen::Vector3f(offset(rng), offset(rng), offset(rng)),
                      c + Eigen::Vector3f(offset(rng), offset(rng), offset(rng)),
                      c + Eigen::Vector3f(offset(rng), offset(rng), offset(rng))});
    }
    ColoredMesh mesh;
    mesh.vertices_world.resize(3, static_cast<Eigen::Index>(3 * tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i) {
      mesh.vertices_world.col(static_cast<Eigen::Index>(3 * i)) = tris[i].a;
      mesh.vertices_world.col(static_cast<Eigen::Index>(3 * i + 1)) = tris[i].b;
      mesh.vertices_world.col(static_cast<Eigen::Index>(3 * i + 2)) = tris[i].c;
      for (int j = 0; j < 3; ++j) mesh.triangles.push_back(static_cast<int>(3 * i) + j);
      mesh.triangle_colors.push_back(idColor(i));
    }
    Rasterizer r(k, near);
    r.clear(Rgb8{});
    RasterizerLight unlit;
    unlit.enabled = false;
    r.drawMesh(mesh, Eigen::Isometry3f::Identity(), unlit);
    total_culled += r.stats().culled;
    total_clipped += r.stats().clipped;

    std::vector<int> id;
    std::vector<double> depth;
    rayCast(k, near, tris, id, depth);
    std::vector<bool> robust(id.size(), true);
    for (const auto& [du, dv] : {std::pair{0.01, 0.0}, {-0.01, 0.0}, {0.0, 0.01}, {0.0, -0.01}}) {
      std::vector<int> id_offset;
      std::vector<double> depth_offset;
      rayCast(k, near, tris, id_offset, depth_offset, du, dv);
      for (std::size_t p = 0; p < id.size(); ++p) robust[p] = robust[p] && id_offset[p] == id[p];
    }
    std::set<int> seen_reference, seen_raster;
    for (std::size_t p = 0; p < id.size(); ++p) {
      const Rgb8 c = r.color()[p];
      const int raster_id = (c.r | (c.g << 8) | (c.b << 16)) - 1;
      if (raster_id >= 0) seen_raster.insert(raster_id);
      if (!robust[p]) {
        ++fragile_pixels;
        continue;
      }
      ++robust_pixels;
      if (id[p] >= 0) seen_reference.insert(id[p]);
      ASSERT_EQ(raster_id, id[p]) << "scene " << scene << " pixel " << p % 80 << "," << p / 80;
      if (id[p] >= 0) {
        EXPECT_NEAR(1.0 / r.inverseDepth()[p], depth[p], 1e-5 * depth[p] * depth[p] + 1e-6);
      }
    }
    visible_triangles += seen_reference.size();
    for (const int t : seen_reference) {
      EXPECT_TRUE(seen_raster.count(t)) << "scene " << scene << ": triangle " << t << " dropped";
    }
  }
  EXPECT_GT(total_culled, 100u);  // the scenes do exercise culling ...
  EXPECT_GT(total_clipped, 10u);  // ... and near-plane clipping
  EXPECT_GT(visible_triangles, 100u);
  EXPECT_LT(fragile_pixels, robust_pixels / 100);
}

TEST(Rasterizer, NonFiniteVerticesSkipTheirTrianglesOnly) {
  const CameraIntrinsics k = smallIntrinsics();
  Rasterizer r(k, 0.01f);
  r.clear(Rgb8{});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  r.drawTriangle({-5.f, -5.f, 2.f}, {5.f, -5.f, 2.f}, {0.f, nan, 2.f}, Rgb8{1, 0, 0});
  r.drawTriangle({-5.f, -5.f, 2.f}, {inf, -5.f, 2.f}, {0.f, 5.f, 2.f}, Rgb8{1, 0, 0});
  // A vertex so far aside that its projection overflows a float: clamped to the guard band,
  // the triangle is still drawn (and must not break the integer edge functions).
  r.drawTriangle({0.f, 0.f, 2.f}, {1e38f, 0.f, 0.5f}, {0.f, 1.f, 2.f}, Rgb8{1, 0, 0});
  r.drawTriangle({-50.f, -50.f, 3.f}, {50.f, -50.f, 3.f}, {0.f, 80.f, 3.f}, Rgb8{7, 7, 7});
  EXPECT_EQ(r.stats().invalid, 2u);
  for (std::size_t p = 0; p < r.color().size(); ++p) {
    if (r.color()[p] == (Rgb8{7, 7, 7})) continue;
    ASSERT_EQ(r.color()[p], (Rgb8{1, 0, 0}));  // the clamped triangle
  }
  EXPECT_EQ(r.color()[static_cast<std::size_t>(47 * k.width)], (Rgb8{7, 7, 7}));
  EXPECT_EQ(r.color()[static_cast<std::size_t>(24 * k.width + 40)], (Rgb8{1, 0, 0}));
}

TEST(Rasterizer, LightingShadesByTwoSidedLambert) {
  const CameraIntrinsics k = smallIntrinsics();
  Rasterizer r(k, 0.01f);
  RasterizerLight light;
  light.toward_light_optical = Eigen::Vector3f(0.f, 0.f, -1.f);  // light shining along +z
  light.ambient = 0.5f;
  light.diffuse = 0.5f;
  ColoredMesh mesh;
  mesh.vertices_world.resize(3, 3);
  // A triangle in front of the camera on a plane whose normal is 60 deg from the optical axis
  // (normal (sin 60, 0, cos 60)): |cos| = 0.5 with the light along the axis.
  const float t60 = std::sqrt(3.f);
  mesh.vertices_world.col(0) = Eigen::Vector3f(-0.5f, -3.f, 2.f + 0.5f * t60);
  mesh.vertices_world.col(1) = Eigen::Vector3f(0.5f, -3.f, 2.f - 0.5f * t60);
  mesh.vertices_world.col(2) = Eigen::Vector3f(0.f, 3.f, 2.f);
  mesh.triangles = {0, 1, 2};
  mesh.triangle_colors = {Rgb8{200, 100, 40}};
  for (const bool flip : {false, true}) {
    if (flip) mesh.triangles = {0, 2, 1};  // the other face: same brightness (two-sided)
    r.clear(Rgb8{});
    r.drawMesh(mesh, Eigen::Isometry3f::Identity(), light);
    const Rgb8 c = r.color()[static_cast<std::size_t>(24 * k.width + 32)];
    EXPECT_EQ(c, (Rgb8{150, 75, 30})) << "flip " << flip;  // 0.5 + 0.5 * 0.5 = 0.75
  }
}

}  // namespace
}  // namespace haptic_exploration::sim
