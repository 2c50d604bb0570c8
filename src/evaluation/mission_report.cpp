// report.json and the PNG figures of a mission: maps as in Fig. 3-4 and 7-9, explored area vs
// time, and the evolution of the predictions (Fig. 11) and of their entropies (Fig. 12).

#include "haptic_exploration/evaluation/mission_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "figures.hpp"
#include "haptic_exploration/evaluation/output_files.hpp"

namespace haptic_exploration::evaluation {
namespace {

const cv::Vec3b kUnknown(225, 225, 225);
const cv::Vec3b kFree(90, 190, 90);               // green: traversable (Fig. 3b)
const cv::Vec3b kObstacle(60, 60, 215);           // red: untraversable obstacle
const cv::Vec3b kTooClose(60, 215, 235);          // yellow: too close to an obstacle
const cv::Vec3b kPassableObstacle(220, 140, 40);  // blue: apparent obstacle learned traversable
const cv::Vec3b kGround(235, 215, 170);           // light blue ground (Fig. 3a)
const cv::Vec3b kRobot(0, 0, 0);
const cv::Vec3b kPath(200, 60, 200);

template <class T>
bool valid(const GridLayer<T>& layer, std::size_t i) {
  return i < layer.size() && std::isfinite(static_cast<double>(layer.data()[i]));
}

struct MapFigure {
  const TerrainLayers& layers;
  cv::Mat render(const std::string& title, const std::function<cv::Vec3b(std::size_t)>& color,
                 const std::vector<LegendEntry>& legend, const std::vector<CellIndex>& overlay = {},
                 cv::Vec3b overlay_color = kPath) const {
    const GridLayer<std::int8_t>& g = layers.geometric;
    std::vector<std::uint8_t> marks(g.size(), 0);
    for (const CellIndex c : overlay) {
      if (g.contains(c)) marks[g.offset(c)] = 1;
    }
    return renderMap(
        title, g.width(), g.height(), layers.resolution_m,
        [&](int col, int row) {
          const std::size_t i =
              static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width()) +
              static_cast<std::size_t>(col);
          return marks[i] ? overlay_color : color(i);
        },
        legend, g.width() > 250 ? 2 : 4);
  }
};

nlohmann::json summaryJson(const PredictionSummary& p) {
  return {{"obstacle_cells", p.obstacle_cells},
          {"haptic_cells", p.haptic_cells},
          {"training_samples", p.training_samples},
          {"sure", p.sure},
          {"unsure", p.unsure},
          {"traversable", p.traversable},
          {"untraversable", p.untraversable}};
}

}  // namespace

std::vector<std::string> writeMissionReport(const MissionReportContext& context,
                                            const Explorer& explorer, const MissionResult& result,
                                            const std::string& out_dir) {
  makeOutputDirectory(out_dir);
  std::vector<std::string> written;
  const auto path = [&](const std::string& name) { return out_dir + "/" + name; };

  // ---- report.json ----
  nlohmann::json report;
  report["world"] = context.world;
  // The mode the explorer ran; a driver that switched learning off in the context (the nodes'
  // `learning` parameter) ran the baseline.
  ExplorationMode mode = effectiveMode(explorer.params());
  if (!context.learning && mode == ExplorationMode::kProposed) mode = ExplorationMode::kBaseline;
  report["mode"] = toString(mode);
  const ForcePredictorParams& predictor = explorer.params().terrain.predictor;
  report["descriptor"] = predictor.descriptor == DescriptorKind::kAb ? "ab" : "hist";
  report["lengthscale"] = predictor.gp.lengthscale;
  report["seed"] = context.seed;
  report["driver"] = context.driver;
  // Without ground truth (a replay) the reachable floor is unknown: null, not 0.
  report["ground_truth"] = result.ground_truth;
  report["explored_fraction"] =
      result.ground_truth ? nlohmann::json(result.explored_fraction) : nlohmann::json();
  report["explored_area_m2"] = result.explored_area_m2;
  report["observed_area_m2"] = explorer.terrain().observedAreaM2();  // every observed cell
  report["reachable_area_m2"] =
      result.ground_truth ? nlohmann::json(result.reachable_area_m2) : nlohmann::json();
  nlohmann::json explored_names = nlohmann::json::array();
  nlohmann::json sections = nlohmann::json::array();
  for (const SectionResult& s : result.sections) {
    if (s.explored) explored_names.push_back(s.name);
    sections.push_back({{"name", s.name},
                        {"reachable_area_m2", s.reachable_area_m2},
                        {"explored_area_m2", s.explored_area_m2},
                        {"explored_fraction",
                         s.reachable_area_m2 > 0 ? s.explored_area_m2 / s.reachable_area_m2 : 0.0},
                        {"explored", s.explored}});
  }
  report["sections_explored"] = explored_names;
  report["sections"] = sections;
  report["haptic_samples"] = result.haptic_samples;
  report["haptic_cells"] = result.haptic_cells;
  report["samplings"] = result.samplings;
  report["decisions"] = result.decisions;
  report["path_length_m"] = result.path_length_m;
  report["camera_frames"] = result.camera_frames;
  report["bumper_readings"] = result.bumper_readings;
  report["sim_time_s"] = result.sim_time_s;
  report["wall_time_s"] = result.wall_time_s;
  report["real_time_factor"] =
      result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0.0;
  report["finished_reason"] = result.finished_reason;
  report["finished_detail"] = result.finished_detail;
  // NaN is not JSON: a mean over no cells reports null.
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  report["unresolved_obstacle_cells"] = result.unresolved_obstacle_cells;
  report["unresolved_mean_entropy_nat"] = result.unresolved_obstacle_cells > 0
                                              ? number(result.unresolved_mean_entropy_nat)
                                              : nlohmann::json();
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectResult& o : result.objects) {
    objects.push_back({{"name", o.name},
                       {"kind", o.kind},
                       {"push_force_N", number(o.push_force_N)},
                       {"predicted_cells", o.predicted_cells},
                       {"mean_predicted_force_N", number(o.mean_predicted_force_N)},
                       {"traversable_fraction", o.traversable_fraction},
                       {"mean_entropy_nat", number(o.mean_entropy_nat)},
                       {"haptic_cells", o.haptic_cells},
                       {"mean_haptic_force_N", number(o.mean_haptic_force_N)},
                       {"unresolved_cells", o.unresolved_cells}});
  }
  report["objects"] = objects;
  if (result.ground_truth) {
    report["unresolved_on_walls"] = result.unresolved_on_walls;
    report["unresolved_elsewhere"] = result.unresolved_elsewhere;
    report["unresolved_outside_sections"] = result.unresolved_outside_sections;
  }
  report["final_predictions"] = summaryJson(explorer.terrain().predictionSummary());
  nlohmann::json series = nlohmann::json::array();
  for (const MissionSample& s : result.series) {
    series.push_back({{"sim_time_s", s.sim_time_s},
                      {"explored_area_m2", s.explored_area_m2},
                      {"observed_area_m2", s.observed_area_m2},
                      {"reason", s.reason},
                      {"reflex", s.reflex},
                      {"haptic_readings", s.haptic_readings},
                      {"path_length_m", s.path_length_m},
                      {"section_explored_m2", s.section_explored_m2},
                      {"predictions", summaryJson(s.predictions)}});
  }
  report["series"] = series;
  writeTextFileAtomically(path("report.json"), report.dump(2) + "\n");
  written.push_back(path("report.json"));

  // ---- maps ----
  const TerrainLayers& layers = explorer.terrain().layers();
  if (!layers.geometric.empty()) {
    const MapFigure fig{layers};
    const auto& geo = layers.geometric.data();
    const auto& trav = layers.traversable.data();
    std::vector<CellIndex> path_cells;
    const ElevationMap& map = explorer.terrain().map();
    for (const Eigen::Vector2d& p : explorer.path()) {
      CellIndex c;
      if (map.tryToIndex(p, c)) path_cells.push_back(c);
    }
    CellIndex robot;
    if (context.robot_map && map.tryToIndex(*context.robot_map, robot)) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) path_cells.push_back({robot.x + dx, robot.y + dy});
    }
    // Fig. 3b / 7-9a: traversability with the learned passable obstacles (Fig. 1's blue).
    written.push_back(path("traversability.png"));
    writePng(
        written.back(),
        fig.render(
            "Traversability (eq. 4): free, obstacle, too close, learned passable; path and robot",
            [&](std::size_t i) {
              if (geo[i] == kGeomUnknown) return kUnknown;
              if (trav[i] == 0) return kObstacle;
              if (geo[i] == kGeomObstacle) return kPassableObstacle;
              if (!layers.too_close.empty() && layers.too_close.data()[i]) return kTooClose;
              return kFree;
            },
            {{"unknown", kUnknown},
             {"traversable", kFree},
             {"obstacle", kObstacle},
             {"too close", kTooClose},
             {"obstacle, passable", kPassableObstacle},
             {"path / robot", kPath}},
            path_cells));
    // Fig. 3a / 7-9c: colour features of the obstacles, ground in light blue.
    written.push_back(path("color_features.png"));
    writePng(written.back(),
             fig.render("Coloured elevation map: obstacle colours (ground light blue)",
                        [&](std::size_t i) {
                          if (geo[i] == kGeomUnknown) return kUnknown;
                          if (geo[i] == kGeomTraversable) return kGround;
                          const Rgb8 c = layers.color.data()[i];
                          return cv::Vec3b(c.b, c.g, c.r);
                        },
                        {{"unknown", kUnknown}, {"ground", kGround}}));
    // Elevation.
    float zmax = 0.05f;
    for (float z : layers.elevation.data()) {
      if (std::isfinite(z)) zmax = std::max(zmax, z);
    }
    written.push_back(path("elevation.png"));
    writePng(written.back(),
             withColorBar(fig.render("Elevation [m]",
                                     [&](std::size_t i) {
                                       return valid(layers.elevation, i)
                                                  ? colorScale(layers.elevation.data()[i] / zmax)
                                                  : kUnknown;
                                     },
                                     {{"unknown", kUnknown}}),
                          "elevation [m]", 0.0, zmax));
    // Fig. 4a: measured force.
    written.push_back(path("haptic_force.png"));
    writePng(written.back(),
             withColorBar(fig.render("Measured force to pass through [N] (Fig. 4a)",
                                     [&](std::size_t i) {
                                       if (valid(layers.haptic_force, i)) {
                                         return colorScale(
                                             std::log10(1.0 + layers.haptic_force.data()[i]) / 2.0);
                                       }
                                       return geo[i] == kGeomUnknown ? kUnknown
                                                                     : cv::Vec3b(250, 250, 250);
                                     },
                                     {{"unknown", kUnknown}}),
                          "log10(1 + F) [N]", 0.0, 2.0));
    // Fig. 4b: predicted force.
    written.push_back(path("predicted_force.png"));
    writePng(
        written.back(),
        withColorBar(
            fig.render("Predicted force to pass through [N] (Fig. 4b)",
                       [&](std::size_t i) {
                         if (valid(layers.predicted_force, i)) {
                           return colorScale(
                               std::log10(1.0 + std::max(0.f, layers.predicted_force.data()[i])) /
                               2.0);
                         }
                         return geo[i] == kGeomUnknown ? kUnknown : cv::Vec3b(250, 250, 250);
                       },
                       {{"unknown", kUnknown}}),
            "log10(1 + mu_F) [N]", 0.0, 2.0));
    // Fig. 4c: differential entropy.
    written.push_back(path("prediction_entropy.png"));
    writePng(written.back(),
             withColorBar(fig.render("Differential entropy of prediction [nat] (Fig. 4c)",
                                     [&](std::size_t i) {
                                       if (valid(layers.predicted_entropy, i)) {
                                         return colorScale(
                                             (layers.predicted_entropy.data()[i] - kEntropyMin) /
                                             (kEntropyMax - kEntropyMin));
                                       }
                                       return geo[i] == kGeomUnknown ? kUnknown
                                                                     : cv::Vec3b(250, 250, 250);
                                     },
                                     {{"unknown", kUnknown}}),
                          "entropy [nat]", kEntropyMin, kEntropyMax));
    // Fig. 3c: information gain of the geometric model (not computed in frontier mode).
    if (layers.information_gain.size() == layers.geometric.size()) {
      float imax = 1e-3f;
      for (float v : layers.information_gain.data()) imax = std::max(imax, v);
      written.push_back(path("information_gain.png"));
      writePng(
          written.back(),
          withColorBar(fig.render("Information gain I_model (eq. 8) (Fig. 3c)",
                                  [&](std::size_t i) {
                                    if (geo[i] == kGeomUnknown) return kUnknown;
                                    return colorScale(layers.information_gain.data()[i] / imax);
                                  },
                                  {{"unknown", kUnknown}}),
                       "I_model", 0.0, imax));
    }
  }

  // ---- time series ----
  PlotSeries explored{"explored", {}, {}, cv::Scalar(60, 140, 30)};
  PlotSeries observed{"observed (all cells)", {}, {}, cv::Scalar(200, 120, 40)};
  PlotSeries sure{"sure", {}, {}, cv::Scalar(90, 170, 90)};
  PlotSeries unsure{"unsure", {}, {}, cv::Scalar(80, 200, 240)};
  PlotSeries trav{"traversable", {}, {}, cv::Scalar(220, 140, 40)};
  PlotSeries untrav{"untraversable", {}, {}, cv::Scalar(60, 60, 215)};
  std::vector<double> times;
  std::vector<std::vector<double>> histograms;
  for (const MissionSample& s : result.series) {
    explored.x.push_back(s.sim_time_s);
    explored.y.push_back(s.explored_area_m2);
    observed.x.push_back(s.sim_time_s);
    observed.y.push_back(s.observed_area_m2);
    const double n = static_cast<double>(std::max<std::size_t>(1, s.predictions.obstacle_cells));
    for (PlotSeries* p : {&sure, &unsure, &trav, &untrav}) p->x.push_back(s.sim_time_s);
    sure.y.push_back(s.predictions.sure / n);
    unsure.y.push_back(s.predictions.unsure / n);
    trav.y.push_back(s.predictions.traversable / n);
    untrav.y.push_back(s.predictions.untraversable / n);
    times.push_back(s.sim_time_s);
    histograms.push_back(s.entropy_histogram);
  }
  PlotSeries reachable{"reachable floor",
                       {0.0, result.sim_time_s},
                       {result.reachable_area_m2, result.reachable_area_m2},
                       cv::Scalar(120, 120, 120)};
  written.push_back(path("explored_area.png"));
  std::vector<PlotSeries> areas{explored, observed};
  if (result.ground_truth) areas.push_back(reachable);
  writePng(written.back(),
           renderLinePlot({"Explored area vs time", "sim time [s]", "area [m^2]"}, areas));
  written.push_back(path("prediction_certainty.png"));
  writePng(written.back(),
           renderStackedPlot({"Predictions of apparent obstacles: sure vs unsure (Fig. 11)",
                              "sim time [s]", "fraction of cells"},
                             {sure, unsure}));
  written.push_back(path("prediction_traversability.png"));
  writePng(written.back(), renderStackedPlot({"Predictions: traversable vs untraversable (Fig. 11)",
                                              "sim time [s]", "fraction of cells"},
                                             {trav, untrav}));
  written.push_back(path("entropy_evolution.png"));
  writePng(written.back(),
           renderHistogramEvolution({"Prediction entropy distribution over time (Fig. 12)",
                                     "sim time [s]", "entropy [nat]"},
                                    times, histograms, kEntropyMin, kEntropyMax));
  return written;
}

}  // namespace haptic_exploration::evaluation
