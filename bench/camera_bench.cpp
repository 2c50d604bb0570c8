// Simulated RGB-D camera: the CPU z-buffer rasteriser (RgbdCamera) against its anchor, the same
// depth image from Bullet ray casts (btCollisionWorld::rayTest per pixel on a
// btBvhTriangleMeshShape of the same triangles), at 320x240 and 640x480, on two scenes: a
// synthetic indoor arena like the paper's (walls, wooden boxes, two purple cloth curtains of
// 20 x 12 nodes) seen from eight poses, and the simulator's own worlds/arena_indoor.yaml as the
// hexapod walks into the first curtain (Bullet-deformed cloth, robot meshes included).
//
//   ./build/bench/camera_bench [--benchmark_filter=...]
//
// After the timings it prints the depth agreement between the two (noise off) over all poses and
// the speed ratio of each resolution.

#include <benchmark/benchmark.h>
#include <btBulletCollisionCommon.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/sim/d435_noise.hpp"
#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace {

using haptic_exploration::Rgb8;
using haptic_exploration::RgbdFrame;
using haptic_exploration::sim::ColoredMesh;
using haptic_exploration::sim::RgbdCamera;
using haptic_exploration::sim::RgbdCameraParams;

constexpr double kPi = 3.14159265358979323846;

// Box with yaw about its vertical axis, 12 triangles wound counter-clockwise seen from outside.
ColoredMesh box(const Eigen::Vector3f& centre, const Eigen::Vector3f& size, float yaw_rad,
                Rgb8 color) {
  ColoredMesh m;
  m.vertices_world.resize(3, 8);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f corner((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f,
                                 (i & 4) ? 0.5f : -0.5f);
    m.vertices_world.col(i) = centre + R * corner.cwiseProduct(size);
  }
  m.triangles = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  m.triangle_colors.assign(12, color);
  return m;
}

ColoredMesh wallBetween(float x0, float y0, float x1, float y1, float z0, float z1) {
  const float thickness = 0.1f;
  const Eigen::Vector3f lo(std::min(x0, x1) - 0.5f * thickness, std::min(y0, y1) - 0.5f * thickness,
                           z0);
  const Eigen::Vector3f hi(std::max(x0, x1) + 0.5f * thickness, std::max(y0, y1) + 0.5f * thickness,
                           z1);
  return box(0.5f * (lo + hi), hi - lo, 0.0f, Rgb8{235, 235, 230});
}

// A curtain hanging in the plane x = x_plane between y0 and y1, pinned at z_top, 20 x 12 nodes,
// with the folds and the sway a pushed cloth has.
ColoredMesh curtain(float x_plane, float y0, float y1, float z_top, float height, float phase) {
  const int nu = 20, nv = 12;
  ColoredMesh m;
  m.vertices_world.resize(3, nu * nv);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const float s = static_cast<float>(i) / (nu - 1);
      const float t = static_cast<float>(j) / (nv - 1);
      const float fold = 0.04f * std::sin(2.0f * static_cast<float>(kPi) * (4.0f * s + phase));
      const float sway = 0.12f * t * t * std::sin(static_cast<float>(kPi) * s);
      m.vertices_world.col(j * nu + i) =
          Eigen::Vector3f(x_plane + fold + sway, y0 + s * (y1 - y0), z_top - t * height);
    }
  }
  for (int j = 0; j + 1 < nv; ++j) {
    for (int i = 0; i + 1 < nu; ++i) {
      const int a = j * nu + i;
      m.triangles.insert(m.triangles.end(), {a, a + 1, a + nu + 1, a, a + nu + 1, a + nu});
      // Woven fabric: the purple varies a little from cell to cell.
      const std::uint8_t shade = static_cast<std::uint8_t>(110 + 6 * ((i + j) % 3));
      m.triangle_colors.push_back(Rgb8{shade, 30, static_cast<std::uint8_t>(shade + 20)});
      m.triangle_colors.push_back(Rgb8{shade, 30, static_cast<std::uint8_t>(shade + 20)});
    }
  }
  return m;
}

// The paper's escape arena in spirit (Section 5.2): an office room 5 x 4 m with white walls and
// brown wooden boxes whose only exit is a purple curtain, into a 1 m corridor split by a second
// curtain.
std::vector<ColoredMesh> arenaScene() {
  std::vector<ColoredMesh> scene;
  scene.push_back(
      box({5.0f, 2.0f, -0.05f}, {10.4f, 4.4f, 0.1f}, 0.0f, Rgb8{170, 160, 140}));  // floor
  const float h = 1.0f;
  scene.push_back(wallBetween(0.f, 0.f, 5.f, 0.f, 0.f, h));
  scene.push_back(wallBetween(0.f, 4.f, 5.f, 4.f, 0.f, h));
  scene.push_back(wallBetween(0.f, 0.f, 0.f, 4.f, 0.f, h));
  scene.push_back(wallBetween(5.f, 0.f, 5.f, 1.5f, 0.f, h));     // room/corridor wall, left of door
  scene.push_back(wallBetween(5.f, 2.5f, 5.f, 4.f, 0.f, h));     // right of door
  scene.push_back(wallBetween(5.f, 1.5f, 5.f, 2.5f, 0.65f, h));  // lintel over curtain 1
  scene.push_back(wallBetween(5.f, 1.5f, 10.f, 1.5f, 0.f, h));   // corridor walls
  scene.push_back(wallBetween(5.f, 2.5f, 10.f, 2.5f, 0.f, h));
  scene.push_back(wallBetween(10.f, 1.5f, 10.f, 2.5f, 0.f, h));
  scene.push_back(wallBetween(7.5f, 1.5f, 7.5f, 2.5f, 0.65f, h));  // lintel over curtain 2
  const Rgb8 wood{139, 90, 43};
  scene.push_back(box({1.2f, 0.8f, 0.2f}, {0.4f, 0.4f, 0.4f}, 0.3f, wood));
  scene.push_back(box({2.5f, 3.0f, 0.25f}, {0.6f, 0.4f, 0.5f}, 0.0f, wood));
  scene.push_back(box({3.2f, 1.2f, 0.15f}, {0.5f, 0.5f, 0.3f}, 0.7f, wood));
  scene.push_back(box({1.8f, 2.2f, 0.2f}, {0.3f, 0.6f, 0.4f}, -0.4f, wood));
  scene.push_back(box({4.2f, 3.3f, 0.3f}, {0.5f, 0.5f, 0.6f}, 0.1f, wood));
  scene.push_back(box({0.6f, 3.2f, 0.2f}, {0.4f, 0.4f, 0.4f}, 0.0f, wood));
  scene.push_back(box({6.3f, 1.8f, 0.15f}, {0.4f, 0.3f, 0.3f}, 0.2f, wood));
  scene.push_back(box({8.8f, 2.2f, 0.2f}, {0.4f, 0.4f, 0.4f}, 0.5f, wood));
  scene.push_back(curtain(5.0f, 1.55f, 2.45f, 0.62f, 0.6f, 0.0f));
  scene.push_back(curtain(7.5f, 1.55f, 2.45f, 0.62f, 0.6f, 0.3f));
  return scene;
}

// Optical frame of a forward camera 0.25 m above the floor at (x, y), yaw about world z, pitched
// down by 15 deg (REP-103 optical axes: z forward, x right, y down).
Eigen::Isometry3d cameraPose(double x, double y, double yaw_deg) {
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(15.0 * kPi / 180.0, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               R_body_optical;
  T.translation() = Eigen::Vector3d(x, y, 0.25);
  return T;
}

// Poses a mission passes through: across the room, up to and into curtain 1 (the last two put
// the cloth at 0.6 m and inside the near range), at a wall, along the corridor.
std::vector<Eigen::Isometry3d> cameraPoses() {
  return {cameraPose(0.5, 2.0, 0.0),  cameraPose(2.5, 2.0, 0.0),  cameraPose(4.4, 2.0, 0.0),
          cameraPose(4.85, 2.0, 0.0), cameraPose(0.6, 0.5, 45.0), cameraPose(3.5, 3.4, 90.0),
          cameraPose(6.0, 2.0, 0.0),  cameraPose(3.4, 2.2, 160.0)};
}

std::size_t triangleCount(const std::vector<ColoredMesh>& scene) {
  std::size_t n = 0;
  for (const ColoredMesh& m : scene) n += m.triangles.size() / 3;
  return n;
}

// ---- anchor: Bullet ray casts -------------------------------------------------------------------
class BulletDepthCamera {
 public:
  explicit BulletDepthCamera(const std::vector<ColoredMesh>& scene)
      : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &configuration_) {
    for (const ColoredMesh& m : scene) {
      for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
        const auto v = [&](int k) {
          const Eigen::Vector3f p =
              m.vertices_world.col(m.triangles[t + static_cast<std::size_t>(k)]);
          return btVector3(p.x(), p.y(), p.z());
        };
        mesh_.addTriangle(v(0), v(1), v(2));
      }
    }
    shape_ = std::make_unique<btBvhTriangleMeshShape>(&mesh_, /*useQuantizedAabbCompression=*/true);
    object_.setCollisionShape(shape_.get());
    world_.addCollisionObject(&object_);
    world_.updateAabbs();
  }

  /// z of the first hit along the ray through image point (u, v) [m], 0 if none within reach.
  double rayDepth(const haptic_exploration::CameraIntrinsics& k,
                  const Eigen::Isometry3d& T_world_optical, double u, double v, double reach) {
    const Eigen::Vector3d o = T_world_optical.translation();
    const Eigen::Vector3d end =
        T_world_optical * (reach * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0));
    const btVector3 from(static_cast<btScalar>(o.x()), static_cast<btScalar>(o.y()),
                         static_cast<btScalar>(o.z()));
    const btVector3 to(static_cast<btScalar>(end.x()), static_cast<btScalar>(end.y()),
                       static_cast<btScalar>(end.z()));
    btCollisionWorld::ClosestRayResultCallback hit(from, to);
    world_.rayTest(from, to, hit);
    return hit.hasHit() ? hit.m_closestHitFraction * reach : 0.0;
  }

  /// Depth image (z in the optical frame, 0 = no return) by one ray per pixel centre.
  void render(const RgbdCameraParams& params, const haptic_exploration::CameraIntrinsics& k,
              const Eigen::Isometry3d& T_world_optical, std::vector<float>& depth) {
    depth.assign(static_cast<std::size_t>(k.width * k.height), 0.0f);
    const double reach = 1.01 * params.max_range_m;  // rays end just past z = max range
    const Eigen::Vector3d o = T_world_optical.translation();
    const btVector3 from(static_cast<btScalar>(o.x()), static_cast<btScalar>(o.y()),
                         static_cast<btScalar>(o.z()));
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);  // z = 1
        const Eigen::Vector3d end = T_world_optical * (reach * ray);
        const btVector3 to(static_cast<btScalar>(end.x()), static_cast<btScalar>(end.y()),
                           static_cast<btScalar>(end.z()));
        btCollisionWorld::ClosestRayResultCallback hit(from, to);
        world_.rayTest(from, to, hit);
        if (!hit.hasHit()) continue;
        const double z = hit.m_closestHitFraction * reach;
        if (z >= params.min_range_m && z <= params.max_range_m) {
          depth[static_cast<std::size_t>(v * k.width + u)] = static_cast<float>(z);
        }
      }
    }
  }

 private:
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_;
  btTriangleMesh mesh_{/*use32bitIndices=*/true, /*use4componentVertices=*/false};
  std::unique_ptr<btBvhTriangleMeshShape> shape_;
  btCollisionObject object_;
};

RgbdCameraParams paramsFor(int width, int height, bool noise) {
  RgbdCameraParams p;
  p.width = width;
  p.height = height;
  p.noise.enabled = noise;
  return p;
}

// A sequence of frames to render: the scene as it was at each frame (cloth deforms) and the
// camera pose then.
struct Walk {
  std::string name;
  std::vector<std::vector<ColoredMesh>> scenes;
  std::vector<Eigen::Isometry3d> poses;
  std::size_t frames() const { return poses.size(); }
  std::size_t triangles() const { return triangleCount(scenes.front()); }
};

// The synthetic arena above, static, seen from the eight poses.
const Walk& syntheticWalk() {
  static const Walk walk = [] {
    Walk w;
    w.name = "synthetic arena";
    w.poses = cameraPoses();
    w.scenes.assign(w.poses.size(), arenaScene());
    return w;
  }();
  return walk;
}

// The simulator's own arena_indoor world (worlds/arena_indoor.yaml via loadWorld): the hexapod
// walks from its start towards the first curtain and into it, weaving; one frame every
// 0.5 s of sim time, the cloth as Bullet has deformed it then, the robot's own meshes included.
const Walk& simulatorWalk() {
  static const Walk walk = [] {
    Walk w;
    w.name = "simulator arena_indoor";
    haptic_exploration::sim::SimulatorParams params;
    params.include_robot_in_scene = true;
    haptic_exploration::sim::Simulator sim(haptic_exploration::world::loadWorld("arena_indoor"),
                                           params);
    for (int i = 0; i < 24; ++i) {
      // Weaving a little (heading within about +-6 deg) so the views vary, net straight ahead.
      sim.setCommand({0.3, 0.0, 0.2 * std::cos(2.0 * kPi * i / 8.0)});
      sim.advance(0.5);
      w.scenes.emplace_back();
      sim.collectSceneMeshes(w.scenes.back());
      w.poses.push_back(sim.cameraPose());
    }
    return w;
  }();
  return walk;
}

const Walk& walkFor(int which) { return which == 0 ? syntheticWalk() : simulatorWalk(); }

void BM_RasterizerFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Walk& walk = walkFor(static_cast<int>(state.range(2)));
  RgbdCamera camera(paramsFor(w, h, /*noise=*/true));
  RgbdFrame frame;
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    const std::size_t f = i % walk.frames();
    camera.render(walk.scenes[f], walk.poses[f], 0.2 * static_cast<double>(i), frame);
    points += static_cast<std::size_t>(frame.cloud_optical.size());
    benchmark::DoNotOptimize(frame.depth_m.data());
    ++i;
  }
  state.counters["triangles"] = static_cast<double>(walk.triangles());
  state.counters["points_per_frame"] = static_cast<double>(points) / static_cast<double>(i);
  state.SetLabel(walk.name + ": colour+depth+noise+cloud");
}
// Args: width, height, walk (0 = synthetic arena, 1 = simulator arena_indoor).
BENCHMARK(BM_RasterizerFrame)
    ->Args({320, 240, 0})
    ->Args({640, 480, 0})
    ->Args({320, 240, 1})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond);

// The rasterisation alone (transform, cull, clip, fill), without the depth/noise/cloud pass.
void BM_RasterizeOnly(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Walk& walk = walkFor(static_cast<int>(state.range(2)));
  RgbdCamera camera(paramsFor(w, h, /*noise=*/false));
  haptic_exploration::sim::Rasterizer rasterizer(camera.intrinsics(), 0.01f);
  const haptic_exploration::sim::RasterizerLight light;
  std::size_t i = 0, culled = 0, clipped = 0;
  for (auto _ : state) {
    const std::size_t f = i % walk.frames();
    const Eigen::Isometry3f T_optical_world = walk.poses[f].inverse().cast<float>();
    rasterizer.clear(Rgb8{});
    for (const ColoredMesh& m : walk.scenes[f]) rasterizer.drawMesh(m, T_optical_world, light);
    culled += rasterizer.stats().culled;
    clipped += rasterizer.stats().clipped;
    benchmark::DoNotOptimize(rasterizer.inverseDepth().data());
    ++i;
  }
  state.counters["culled_per_frame"] = static_cast<double>(culled) / static_cast<double>(i);
  state.counters["clipped_per_frame"] = static_cast<double>(clipped) / static_cast<double>(i);
  state.SetLabel(walk.name);
}
BENCHMARK(BM_RasterizeOnly)
    ->Args({320, 240, 0})
    ->Args({640, 480, 0})
    ->Args({320, 240, 1})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond);

// The D435 noise pass alone (edges, per-pixel draws, axial noise, holes) on exact frames of the
// walk, each iteration on a fresh copy of one frame's depth.
void BM_D435NoiseOnly(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Walk& walk = walkFor(static_cast<int>(state.range(2)));
  RgbdCamera camera(paramsFor(w, h, /*noise=*/false));
  std::vector<RgbdFrame> exact(walk.frames());
  for (std::size_t f = 0; f < walk.frames(); ++f) {
    camera.render(walk.scenes[f], walk.poses[f], 0.0, exact[f]);
  }
  const std::vector<float> range_per_depth =
      haptic_exploration::sim::D435Noise::rangePerDepth(camera.intrinsics());
  haptic_exploration::sim::D435Noise noise(haptic_exploration::sim::D435NoiseParams{});
  std::vector<float> depth;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const RgbdFrame& frame = exact[seed % exact.size()];
    state.PauseTiming();
    depth = frame.depth_m;
    state.ResumeTiming();
    noise.apply(depth, w, h, range_per_depth, frame.color, seed++);
    benchmark::DoNotOptimize(depth.data());
  }
  state.SetLabel(walk.name);
}
BENCHMARK(BM_D435NoiseOnly)
    ->Args({320, 240, 0})
    ->Args({640, 480, 0})
    ->Args({320, 240, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_BulletRayCastFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Walk& walk = walkFor(static_cast<int>(state.range(2)));
  const RgbdCameraParams params = paramsFor(w, h, /*noise=*/false);
  RgbdCamera camera(params);                               // only for the intrinsics
  std::vector<std::unique_ptr<BulletDepthCamera>> bullet;  // one BVH per frame, built untimed
  for (const auto& frame_scene : walk.scenes) {
    bullet.push_back(std::make_unique<BulletDepthCamera>(frame_scene));
  }
  std::vector<float> depth;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t f = i % walk.frames();
    bullet[f]->render(params, camera.intrinsics(), walk.poses[f], depth);
    benchmark::DoNotOptimize(depth.data());
    ++i;
  }
  state.counters["triangles"] = static_cast<double>(walk.triangles());
  state.SetLabel(walk.name + ": depth only, rayTest per pixel");
}
BENCHMARK(BM_BulletRayCastFrame)
    ->Args({320, 240, 0})
    ->Args({640, 480, 0})
    ->Args({320, 240, 1})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond);

// Depth agreement, noise off, over all frames of a walk: pixels both valid, and pixels only one
// calls valid (silhouettes within the engines' edge tolerances, range limits within float
// precision).
void reportAgreement(const Walk& walk, int width, int height) {
  const RgbdCameraParams params = paramsFor(width, height, /*noise=*/false);
  RgbdCamera camera(params);
  const haptic_exploration::CameraIntrinsics& k = camera.intrinsics();
  std::vector<double> diffs;
  std::size_t only_one = 0, pixels = 0, disagreements = 0, at_silhouette = 0, at_range_limit = 0;
  std::vector<float> depth;
  for (std::size_t f = 0; f < walk.frames(); ++f) {
    const Eigen::Isometry3d& pose = walk.poses[f];
    BulletDepthCamera bullet(walk.scenes[f]);
    const RgbdFrame frame = camera.render(walk.scenes[f], pose, 0.0);
    bullet.render(params, k, pose, depth);
    for (std::size_t p = 0; p < depth.size(); ++p) {
      ++pixels;
      const bool a = frame.depth_m[p] > 0.0f, b = depth[p] > 0.0f;
      if (a && b) {
        diffs.push_back(std::abs(static_cast<double>(frame.depth_m[p]) - depth[p]));
      } else if (a != b) {
        ++only_one;
      }
      // A disagreement (> 2 cm or valid in only one) is "at a silhouette" when Bullet itself sees
      // a depth step of > 2 cm between rays 0.25 px either side of the pixel centre: the centre
      // lies within the engines' edge tolerances of a depth discontinuity. Ours is the 1/512 px
      // vertex snapping; Bullet's btTriangleRaycastCallback accepts hits up to 2e-4 x the
      // triangle's height outside an edge: 0.16 mm for a 1 x 1.35 m wall face, 0.12 px at
      // 0.44 m in a 640 x 480 image (the pixels this classifies were checked one by one: the
      // rasteriser's silhouette is the exact one to within 0.002 px).
      if ((a && b && std::abs(frame.depth_m[p] - depth[p]) > 0.02f) || a != b) {
        ++disagreements;
        const double u = static_cast<double>(p % static_cast<std::size_t>(k.width));
        const double v = static_cast<double>(p / static_cast<std::size_t>(k.width));
        const double reach = 1.01 * params.max_range_m;
        double lo = 1e9, hi = -1e9;
        for (const auto& [du, dv] :
             {std::pair{0.25, 0.0}, {-0.25, 0.0}, {0.0, 0.25}, {0.0, -0.25}}) {
          const double z = bullet.rayDepth(k, pose, u + du, v + dv, reach);
          lo = std::min(lo, z);
          hi = std::max(hi, z);
        }
        const auto at_limit = [&](double z) {
          return std::abs(z - params.min_range_m) < 1e-4 || std::abs(z - params.max_range_m) < 1e-4;
        };
        at_silhouette += hi - lo > 0.02 ? 1 : 0;
        at_range_limit +=
            hi - lo <= 0.02 && (at_limit(frame.depth_m[p]) || at_limit(depth[p])) ? 1 : 0;
      }
    }
  }
  std::sort(diffs.begin(), diffs.end());
  double sum = 0.0;
  for (const double d : diffs) sum += d;
  const auto quantile = [&](double q) {
    return diffs.empty()
               ? 0.0
               : diffs[static_cast<std::size_t>(q * static_cast<double>(diffs.size() - 1))];
  };
  const std::size_t over_2cm =
      static_cast<std::size_t>(diffs.end() - std::upper_bound(diffs.begin(), diffs.end(), 0.02));
  std::printf(
      "depth agreement, %s, %dx%d, %zu frames: %zu pixels both valid; |raster - bullet| mean %.4f "
      "mm, "
      "p99 %.4f mm, p99.9 %.3f mm, max %.1f mm; %zu pixels (%.4f%%) differ by > 2 cm; %zu pixels "
      "(%.4f%%) valid in only one; of these %zu disagreements %zu are at silhouettes, %zu at a "
      "range "
      "limit\n",
      walk.name.c_str(), width, height, walk.frames(), diffs.size(),
      1e3 * sum / std::max<double>(1.0, static_cast<double>(diffs.size())), 1e3 * quantile(0.99),
      1e3 * quantile(0.999), 1e3 * (diffs.empty() ? 0.0 : diffs.back()), over_2cm,
      100.0 * static_cast<double>(over_2cm) / static_cast<double>(pixels), only_one,
      100.0 * static_cast<double>(only_one) / static_cast<double>(pixels), disagreements,
      at_silhouette, at_range_limit);
}

// Console output plus closing lines: how many times faster the rasteriser is, per walk and size.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    // Per-iteration wall time; with --benchmark_repetitions the median aggregate wins.
    for (const Run& run : runs) {
      const std::string name = run.run_name.str();
      if (run.run_type == Run::RT_Iteration && run.iterations > 0 && !median_.count(name)) {
        ms_[name] = 1e3 * run.real_accumulated_time / static_cast<double>(run.iterations);
        cpu_ms_[name] = 1e3 * run.cpu_accumulated_time / static_cast<double>(run.iterations);
      } else if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
        const double to_ms = 1e3 / benchmark::GetTimeUnitMultiplier(run.time_unit);
        ms_[name] = run.GetAdjustedRealTime() * to_ms;
        cpu_ms_[name] = run.GetAdjustedCPUTime() * to_ms;
        median_.insert(name);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    for (int which = 0; which < 2; ++which) {
      for (const char* size : {"320/240", "640/480"}) {
        const std::string args = std::string(size) + "/" + std::to_string(which);
        const auto raster = ms_.find("BM_RasterizerFrame/" + args);
        const auto bullet = ms_.find("BM_BulletRayCastFrame/" + args);
        if (raster == ms_.end() || bullet == ms_.end()) continue;
        const double raster_cpu = cpu_ms_[raster->first], bullet_cpu = cpu_ms_[bullet->first];
        std::printf(
            "%s, %s: rasteriser %.3f ms/frame (CPU %.3f ms), Bullet ray casts %.2f ms/frame "
            "(CPU %.2f ms): %.1fx faster in wall time, %.1fx in CPU time\n",
            walkFor(which).name.c_str(), size, raster->second, raster_cpu, bullet->second,
            bullet_cpu, bullet->second / raster->second, bullet_cpu / raster_cpu);
      }
    }
  }

 private:
  std::map<std::string, double> ms_, cpu_ms_;
  std::set<std::string> median_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (int which = 0; which < 2; ++which) {
    const Walk& walk = walkFor(which);
    std::printf("%s: %zu meshes, %zu triangles, %zu frames\n", walk.name.c_str(),
                walk.scenes.front().size(), walk.triangles(), walk.frames());
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (int which = 0; which < 2; ++which) {
    reportAgreement(walkFor(which), 320, 240);
    reportAgreement(walkFor(which), 640, 480);
  }
  benchmark::Shutdown();
  return 0;
}
