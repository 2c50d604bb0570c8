// haptic_exploration_map_demo: fuses a synthetic RGB-D sweep of a small arena (white walls, brown
// boxes, a purple curtain that swings open half way) into the coloured 2.5D elevation map and
// writes the figures of the paper's Fig. 3a-b:
//   elevation_color.png   coloured elevation map (obstacles in their colour, ground light blue)
//   traversability.png    traversable (green) / obstacle (red) / too close (yellow), eq. (5)-(6)
//   elevation_height.png  heights as a colour ramp
//   map.bin               the map in its persistence format (reloaded to check it)
// Usage: haptic_exploration_map_demo --out DIR [--frames N] [--width W --height H]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "haptic_exploration/map/obstacle_distance.hpp"
#include "test_support/synthetic_scene.hpp"

namespace {

using namespace haptic_exploration;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: haptic_exploration_map_demo --out DIR [--frames N] [--width W] [--height H]\n"
    "  Fuses a synthetic RGB-D sweep of a small arena into the coloured 2.5D elevation map and\n"
    "  writes Fig. 3a-b style PNGs (elevation_color.png, traversability.png,\n"
    "  elevation_height.png) and map.bin into DIR (created if missing).\n"
    "  --frames N   camera frames in the sweep (default 60, >= 2)\n"
    "  --width W    image width in pixels (default 640), --height H (default 480)\n";

struct Options {
  std::string out;
  int frames = 60;
  int width = 640;
  int height = 480;
};

[[noreturn]] void usageError(const std::string& message) {
  std::fprintf(stderr, "haptic_exploration_map_demo: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

int parseInt(const std::string& flag, const std::string& value, int min, int max) {
  char* end = nullptr;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || v < min || v > max) {
    usageError(flag + " expects an integer in [" + std::to_string(min) + ", " +
               std::to_string(max) + "], got '" + value + "'");
  }
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  std::set<std::string> given;  // an option given twice: which value did the caller mean?
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (a != "--out" && a != "--frames" && a != "--width" && a != "--height")
      usageError("unknown argument '" + a + "'");
    if (!given.insert(a).second) usageError("option " + a + " given twice");
    if (i + 1 >= argc) usageError(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--out") o.out = v;
    if (a == "--frames") o.frames = parseInt(a, v, 2, 100000);
    if (a == "--width") o.width = parseInt(a, v, 16, 4096);
    if (a == "--height") o.height = parseInt(a, v, 16, 4096);
  }
  if (o.out.empty()) usageError("--out DIR is required");
  return o;
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// A 4 m x 3 m arena: walls, boxes of several heights (one a 10 cm step the robot climbs), a
// purple curtain across part of it, closed or swung open against the wall.
synthetic::Scene arena(bool curtain_open) {
  synthetic::Scene s;
  s.floor_color = {150, 150, 140};
  const Rgb8 white{235, 235, 230}, brown{139, 90, 43}, dark_brown{110, 70, 35},
      purple{120, 50, 150};
  s.boxes.push_back({{-0.05, -0.05, 0.0}, {4.05, 0.0, 0.5}, white});
  s.boxes.push_back({{-0.05, 3.0, 0.0}, {4.05, 3.05, 0.5}, white});
  s.boxes.push_back({{-0.05, -0.05, 0.0}, {0.0, 3.05, 0.5}, white});
  s.boxes.push_back({{4.0, -0.05, 0.0}, {4.05, 3.05, 0.5}, white});
  s.boxes.push_back({{0.6, 2.1, 0.0}, {1.0, 2.5, 0.3}, brown});
  s.boxes.push_back({{3.0, 0.4, 0.0}, {3.5, 0.9, 0.25}, dark_brown});
  s.boxes.push_back({{1.7, 0.3, 0.0}, {2.3, 0.7, 0.10}, brown});  // a step: traversable
  s.boxes.push_back({{3.1, 2.0, 0.0}, {3.4, 2.6, 0.18}, dark_brown});
  if (curtain_open) {
    s.boxes.push_back({{2.62, 2.25, 0.0}, {2.64, 3.0, 0.8}, purple});  // folded against the wall
  } else {
    s.boxes.push_back({{2.62, 1.4, 0.0}, {2.64, 3.0, 0.8}, purple});
  }
  return s;
}

// Camera pose of frame i: the robot walks a loop through the arena and looks around.
Eigen::Isometry3d sweepPose(int i, int n) {
  const double u = static_cast<double>(i) / n;
  const double a = 2.0 * M_PI * u;
  const Eigen::Vector3d position(2.0 + 1.1 * std::cos(a), 1.5 + 0.8 * std::sin(a), 0.3);
  const double heading = a + M_PI / 2 + 1.1 * std::sin(3.0 * a);  // along the loop, panning
  return synthetic::cameraPose(position, heading, 25.0 * M_PI / 180.0);
}

// Grid window -> image with +y up and each cell `scale` x `scale` pixels.
cv::Mat toImage(const cv::Mat& cells, int scale) {
  cv::Mat flipped, big;
  cv::flip(cells, flipped, 0);
  cv::resize(flipped, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return big;
}

void write(const std::filesystem::path& path, const cv::Mat& image,
           std::vector<std::string>& written) {
  if (!cv::imwrite(path.string(), image)) {
    std::fprintf(stderr, "haptic_exploration_map_demo: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  written.push_back(path.string());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::error_code ec;
  std::filesystem::create_directories(opt.out, ec);
  if (ec || !std::filesystem::is_directory(opt.out)) {
    std::fprintf(stderr, "haptic_exploration_map_demo: cannot create directory '%s': %s\n",
                 opt.out.c_str(), ec.message().c_str());
    return 1;
  }
  const std::filesystem::path dir(opt.out);

  ElevationMapParams params;  // Table 3 defaults; carving every 5th cloud
  ElevationMap map(params);
  const auto intrinsics = synthetic::intrinsics(opt.width, opt.height);
  synthetic::RenderOptions render;
  render.max_range_m = params.max_range_m;
  render.noise_sigma_base_m = params.noise_sigma_base_m;  // D435-like depth noise
  render.noise_sigma_range2_per_m = params.noise_sigma_range2_per_m;
  std::mt19937 rng(42);

  std::printf(
      "haptic_exploration_map_demo: %d frames of %dx%d from a camera 0.3 m above the floor\n",
      opt.frames, opt.width, opt.height);
  std::size_t points = 0, carved = 0, carving_runs = 0;
  Clock::duration render_time{}, integrate_time{};
  std::clock_t integrate_cpu = 0;
  for (int i = 0; i < opt.frames; ++i) {
    const bool curtain_open = i >= opt.frames / 2;
    if (i == opt.frames / 2) std::printf("  frame %d: the curtain swings open\n", i);
    const auto T = sweepPose(i, opt.frames);
    const auto t0 = Clock::now();
    const auto cloud = synthetic::render(arena(curtain_open), T, intrinsics, render, &rng);
    const auto t1 = Clock::now();
    const std::clock_t c1 = std::clock();
    const auto stats = map.integrate(T, cloud, 0.5 * i);  // 2 Hz mapping (Table 2)
    integrate_cpu += std::clock() - c1;
    integrate_time += Clock::now() - t1;
    render_time += t1 - t0;
    points += stats.points_used;
    carved += stats.cells_carved;
    carving_runs += stats.carving_ran ? 1 : 0;
  }
  std::printf(
      "  fused %zu points into %zu cells (%.1f kB, %.1f bytes/cell; OctoMap carving %.1f kB)\n",
      points, map.observedCells(), map.memoryBytes() / 1024.0,
      static_cast<double>(map.memoryBytes()) / map.observedCells(),
      map.carvingMemoryBytes() / 1024.0);
  const double cpu_ms = 1000.0 * static_cast<double>(integrate_cpu) / CLOCKS_PER_SEC;
  std::printf(
      "  integrate: %.2f ms CPU (%.2f ms wall) per frame, incl. OctoMap carving on %zu "
      "frames that lowered %zu cells; rendering took %.1f ms wall\n",
      cpu_ms / opt.frames, ms(integrate_time) / opt.frames, carving_runs, carved, ms(render_time));

  CellIndex lo, hi;
  if (!map.bounds(lo, hi)) {
    std::fprintf(stderr, "haptic_exploration_map_demo: nothing was observed\n");
    return 1;
  }
  const GeometricTraversabilityParams geom_params;
  const ObstacleDistanceParams distance_params;
  (void)computeObstacleDistance(geometricTraversability(map, lo, hi, geom_params), map.resolution(),
                                distance_params);  // warm-up: OpenCV init
  const auto t2 = Clock::now();
  const auto geom = geometricTraversability(map, lo, hi, geom_params);
  const auto t3 = Clock::now();
  const auto distance = computeObstacleDistance(geom, map.resolution(), distance_params);
  const auto t4 = Clock::now();
  const auto elevation = map.elevationLayer(lo, hi);
  const auto colors = map.colorLayer(lo, hi);

  std::size_t n_trav = 0, n_obst = 0, n_close = 0, n_unknown = 0;
  const int w = geom.width(), h = geom.height();
  cv::Mat fig_a(h, w, CV_8UC3), fig_b(h, w, CV_8UC3), height_img(h, w, CV_8UC1, cv::Scalar(0));
  cv::Mat unknown_mask(h, w, CV_8UC1, cv::Scalar(0));
  const cv::Vec3b light_blue(230, 216, 173), black(30, 30, 30);  // OpenCV is BGR
  const cv::Vec3b green(60, 180, 60), red(40, 40, 220), yellow(40, 220, 230);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * w + x;
      const std::int8_t g = geom.data()[k];
      const float z = elevation.data()[k];
      const Rgb8 c = colors.data()[k];
      cv::Vec3b a = black, b = black;
      if (g == kGeomUnknown) {
        ++n_unknown;
        unknown_mask.at<std::uint8_t>(y, x) = 255;
      } else {
        // Fig. 3a: the ground (traversable and near the floor) light blue, obstacles coloured.
        const bool ground = g == kGeomTraversable && z < 0.5 * geom_params.max_step_height_m;
        a = ground ? light_blue : cv::Vec3b(c.b, c.g, c.r);
        if (g == kGeomObstacle) {
          b = red;
          ++n_obst;
        } else if (distance.too_close.data()[k] != 0) {
          b = yellow;
          ++n_close;
        } else {
          b = green;
          ++n_trav;
        }
        height_img.at<std::uint8_t>(y, x) =
            static_cast<std::uint8_t>(std::clamp(20.0f + 235.0f * z / 0.8f, 20.0f, 255.0f));
      }
      fig_a.at<cv::Vec3b>(y, x) = a;
      fig_b.at<cv::Vec3b>(y, x) = b;
    }
  }
  cv::Mat height_color;
  cv::applyColorMap(height_img, height_color, cv::COLORMAP_VIRIDIS);
  height_color.setTo(cv::Scalar(30, 30, 30), unknown_mask);

  std::vector<std::string> written;
  constexpr int kScale = 6;
  write(dir / "elevation_color.png", toImage(fig_a, kScale), written);
  write(dir / "traversability.png", toImage(fig_b, kScale), written);
  write(dir / "elevation_height.png", toImage(height_color, kScale), written);
  const auto map_path = dir / "map.bin";
  map.save(map_path.string());
  ElevationMap reloaded(params);
  reloaded.load(map_path.string());
  written.push_back(map_path.string() + " (reloaded: " + std::to_string(reloaded.observedCells()) +
                    " cells)");

  std::printf(
      "  window %d x %d cells (%.2f m x %.2f m): %zu traversable, %zu obstacle, %zu too "
      "close (robot radius %.2f m), %zu unknown\n",
      w, h, w * map.resolution(), h * map.resolution(), n_trav, n_obst, n_close,
      distance_params.robot_radius_m, n_unknown);
  std::printf("  p_geom (eq. 5-6, t_trav = %.2f m): %.2f ms; distance + c_d (eq. 20): %.2f ms\n",
              geom_params.max_step_height_m, ms(t3 - t2), ms(t4 - t3));
  for (const auto& f : written) std::printf("  wrote %s\n", f.c_str());
  return 0;
}
