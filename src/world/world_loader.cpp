// World files are strict: every key is checked against the list of keys the loader reads, so a
// misspelt key fails loudly (with its line) instead of silently taking a default.

#include "haptic_exploration/world/world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "haptic_exploration/world/world_limits.hpp"

namespace haptic_exploration::world {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const {
    std::ostringstream msg;
    msg << "world file " << source_ << ": line " << (at.Mark().line + 1) << ": key '" << key
        << "': " << what;
    throw std::runtime_error(msg.str());
  }

  void requireMap(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a map");
  }

  /// Throws for keys of `node` that are not in `known`.
  void checkKeys(const YAML::Node& node, const std::string& path,
                 const std::set<std::string>& known) const {
    for (const auto& kv : node) {
      const auto name = kv.first.as<std::string>();
      if (known.count(name) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(kv.first, join(path, name), "unknown key (known: " + list + ")");
      }
    }
  }

  /// Throws for a key given twice in one mapping, anywhere below `node`: yaml-cpp keeps one of
  /// the two and drops the other without a word (which one did the author mean?).
  void checkDuplicateKeys(const YAML::Node& node, const std::string& path) const {
    if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& kv : node) {
        const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
        if (!kv.first.IsScalar()) fail(kv.first, join(path, name), "a key must be a plain name");
        if (!seen.insert(name).second) fail(kv.first, join(path, name), "duplicate key");
        checkDuplicateKeys(kv.second, join(path, name));
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        checkDuplicateKeys(node[i],
                           (path.empty() ? "<root>" : path) + "[" + std::to_string(i) + "]");
      }
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& path,
                      const std::string& key) const {
    const YAML::Node child = map[key];
    if (!child) fail(map, join(path, key), "missing required key");
    return child;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(node, key, "expected a finite number");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(node, key, "expected a number, got '" + node.as<std::string>() + "'");
    }
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v <= 0.0) fail(node, key, "must be > 0");
    return v;
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v != std::floor(v)) fail(node, key, "expected an integer");
    return static_cast<int>(v);
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a string");
    return node.as<std::string>();
  }

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& key, int n) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
      fail(node, key, "expected a list of " + std::to_string(n) + " numbers");
    }
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  Rgb8 color(const YAML::Node& node, const std::string& key) const {
    const Eigen::VectorXd v = vector(node, key, 3);
    Rgb8 c;
    std::uint8_t* channels[3] = {&c.r, &c.g, &c.b};
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0 || v[i] > 255 || v[i] != std::floor(v[i])) {
        fail(node[i], key + "[" + std::to_string(i) + "]", "expected an integer in 0..255");
      }
      *channels[i] = static_cast<std::uint8_t>(v[i]);
    }
    return c;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

WorldObject readObject(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.requireMap(node, path);
  WorldObject o;
  o.name = r.text(r.required(node, path, "name"), Reader::join(path, "name"));
  const std::string kind_key = Reader::join(path, "kind");
  const YAML::Node kind_node = r.required(node, path, "kind");
  const std::string kind = r.text(kind_node, kind_key);
  std::set<std::string> known = {"name",   "kind",      "position_m",  "yaw_deg",
                                 "size_m", "color_rgb", "push_force_N"};
  if (kind == "rigid") {
    o.kind = ObjectKind::kRigid;
    known.insert("shape");
  } else if (kind == "cloth") {
    o.kind = ObjectKind::kCloth;
    known.insert({"mass_kg", "node_spacing_m"});
  } else if (kind == "stalks") {
    o.kind = ObjectKind::kStalks;
    known.insert({"extra_colors_rgb", "stalk_spacing_m", "stalk_diameter_m", "stalk_segments"});
  } else {
    r.fail(kind_node, kind_key, "unknown kind '" + kind + "' (rigid, cloth or stalks)");
  }
  r.checkKeys(node, path, known);

  const std::string pos_key = Reader::join(path, "position_m");
  const YAML::Node pos = r.required(node, path, "position_m");
  if (pos.IsSequence() && pos.size() == 2) {
    const Eigen::VectorXd v = r.vector(pos, pos_key, 2);
    o.position_m = Eigen::Vector3d(v[0], v[1], 0.0);
  } else {
    o.position_m = r.vector(pos, pos_key, 3);
  }
  if (node["yaw_deg"]) o.yaw_deg = r.number(node["yaw_deg"], Reader::join(path, "yaw_deg"));
  const std::string size_key = Reader::join(path, "size_m");
  const YAML::Node size = r.required(node, path, "size_m");
  o.size_m = r.vector(size, size_key, 3);
  o.color = r.color(r.required(node, path, "color_rgb"), Reader::join(path, "color_rgb"));
  if (node["push_force_N"]) {
    o.push_force_N = r.positive(node["push_force_N"], Reader::join(path, "push_force_N"));
  }

  switch (o.kind) {
    case ObjectKind::kRigid: {
      if (node["shape"]) {
        const std::string shape_key = Reader::join(path, "shape");
        const std::string shape = r.text(node["shape"], shape_key);
        if (shape == "box") {
          o.shape = RigidShape::kBox;
        } else if (shape == "cylinder") {
          o.shape = RigidShape::kCylinder;
        } else {
          r.fail(node["shape"], shape_key, "unknown shape '" + shape + "' (box or cylinder)");
        }
      }
      for (int i = 0; i < 3; ++i) {
        if (o.size_m[i] <= 0.0) r.fail(size[i], size_key, "every extent must be > 0");
      }
      break;
    }
    case ObjectKind::kCloth: {
      o.mass_kg = r.positive(r.required(node, path, "mass_kg"), Reader::join(path, "mass_kg"));
      if (node["node_spacing_m"]) {
        o.node_spacing_m = r.positive(node["node_spacing_m"], Reader::join(path, "node_spacing_m"));
      }
      if (o.size_m[0] <= 0.0 || o.size_m[2] <= 0.0) {
        r.fail(size, size_key, "cloth width (x) and height (z) must be > 0");
      }
      if (o.node_spacing_m * 2 > std::min(o.size_m[0], o.size_m[2])) {
        r.fail(node["node_spacing_m"] ? node["node_spacing_m"] : node,
               Reader::join(path, "node_spacing_m"), "needs at least 3 nodes a side");
      }
      break;
    }
    case ObjectKind::kStalks: {
      if (!(o.push_force_N > 0.0)) {
        r.fail(node, Reader::join(path, "push_force_N"),
               "missing required key (stalks are calibrated to it)");
      }
      for (int i = 0; i < 3; ++i) {
        if (o.size_m[i] <= 0.0) r.fail(size[i], size_key, "every extent must be > 0");
      }
      if (node["extra_colors_rgb"]) {
        const std::string key = Reader::join(path, "extra_colors_rgb");
        const YAML::Node list = node["extra_colors_rgb"];
        if (!list.IsSequence()) r.fail(list, key, "expected a list of [r, g, b]");
        for (std::size_t i = 0; i < list.size(); ++i) {
          o.extra_colors.push_back(r.color(list[i], key + "[" + std::to_string(i) + "]"));
        }
      }
      if (node["stalk_spacing_m"]) {
        o.stalk_spacing_m =
            r.positive(node["stalk_spacing_m"], Reader::join(path, "stalk_spacing_m"));
      }
      if (node["stalk_diameter_m"]) {
        o.stalk_diameter_m =
            r.positive(node["stalk_diameter_m"], Reader::join(path, "stalk_diameter_m"));
      }
      if (node["stalk_segments"]) {
        const std::string key = Reader::join(path, "stalk_segments");
        o.stalk_segments = r.integer(node["stalk_segments"], key);
        if (o.stalk_segments < 1 || o.stalk_segments > 8) {
          r.fail(node["stalk_segments"], key, "must be in 1..8");
        }
      }
      break;
    }
  }
  return o;
}

FloorPolygon readPolygon(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() < 3) {
    r.fail(node, path, "expected a list of at least 3 [x, y] points");
  }
  FloorPolygon poly;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const Eigen::VectorXd v = r.vector(node[i], path + "[" + std::to_string(i) + "]", 2);
    poly.emplace_back(v[0], v[1]);
  }
  // Shoelace area: a polygon whose points are collinear or repeated encloses no floor, so the
  // section's explored fraction would divide by zero.
  double twice_area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  if (!(std::abs(0.5 * twice_area) >= kMinSectionArea_m2)) {
    r.fail(node, path,
           "the polygon encloses no area (" + std::to_string(std::abs(0.5 * twice_area)) +
               " m^2, at least " + std::to_string(kMinSectionArea_m2) +
               " m^2, kMinSectionArea_m2)");
  }
  return poly;
}

Section readSection(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.requireMap(node, path);
  r.checkKeys(node, path, {"name", "boxes", "polygons"});
  Section s;
  s.name = r.text(r.required(node, path, "name"), Reader::join(path, "name"));
  if (const YAML::Node boxes = node["boxes"]) {
    const std::string key = Reader::join(path, "boxes");
    if (!boxes.IsSequence()) r.fail(boxes, key, "expected a list of {min_m, max_m}");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string bpath = key + "[" + std::to_string(i) + "]";
      r.requireMap(boxes[i], bpath);
      r.checkKeys(boxes[i], bpath, {"min_m", "max_m"});
      const Eigen::VectorXd lo =
          r.vector(r.required(boxes[i], bpath, "min_m"), Reader::join(bpath, "min_m"), 2);
      const Eigen::VectorXd hi =
          r.vector(r.required(boxes[i], bpath, "max_m"), Reader::join(bpath, "max_m"), 2);
      if (!(hi[0] > lo[0] && hi[1] > lo[1])) {
        r.fail(boxes[i]["max_m"], Reader::join(bpath, "max_m"), "must exceed min_m in x and y");
      }
      const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
      if (!(area >= kMinSectionArea_m2)) {
        r.fail(boxes[i]["max_m"], Reader::join(bpath, "max_m"),
               "the box encloses no area (" + std::to_string(area) + " m^2, at least " +
                   std::to_string(kMinSectionArea_m2) + " m^2, kMinSectionArea_m2)");
      }
      s.polygons_m.push_back({{lo[0], lo[1]}, {hi[0], lo[1]}, {hi[0], hi[1]}, {lo[0], hi[1]}});
    }
  }
  if (const YAML::Node polys = node["polygons"]) {
    const std::string key = Reader::join(path, "polygons");
    if (!polys.IsSequence()) r.fail(polys, key, "expected a list of polygons");
    for (std::size_t i = 0; i < polys.size(); ++i) {
      s.polygons_m.push_back(readPolygon(r, polys[i], key + "[" + std::to_string(i) + "]"));
    }
  }
  if (s.polygons_m.empty()) r.fail(node, path, "a section needs `boxes` or `polygons`");
  return s;
}

WorldDescription parse(const YAML::Node& root, const std::string& source) {
  const Reader r(source);
  r.requireMap(root, "<root>");
  r.checkDuplicateKeys(root, "");
  r.checkKeys(root, "", {"name", "ground", "robot_start", "objects", "sections"});
  WorldDescription w;
  if (root["name"]) w.name = r.text(root["name"], "name");
  if (const YAML::Node ground = root["ground"]) {
    r.requireMap(ground, "ground");
    r.checkKeys(ground, "ground", {"size_m", "color_rgb"});
    if (ground["size_m"]) w.ground_size_m = r.positive(ground["size_m"], "ground.size_m");
    if (ground["color_rgb"]) w.ground_color = r.color(ground["color_rgb"], "ground.color_rgb");
  }
  const YAML::Node start = r.required(root, "", "robot_start");
  r.requireMap(start, "robot_start");
  r.checkKeys(start, "robot_start", {"position_m", "yaw_deg"});
  const Eigen::VectorXd p =
      r.vector(r.required(start, "robot_start", "position_m"), "robot_start.position_m", 2);
  w.robot_start_position_m = p;
  if (start["yaw_deg"]) w.robot_start_yaw_deg = r.number(start["yaw_deg"], "robot_start.yaw_deg");

  const YAML::Node objects = r.required(root, "", "objects");
  if (!objects.IsSequence()) r.fail(objects, "objects", "expected a list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string path = "objects[" + std::to_string(i) + "]";
    w.objects.push_back(readObject(r, objects[i], path));
    if (!names.insert(w.objects.back().name).second) {
      r.fail(objects[i]["name"], path + ".name", "duplicate name '" + w.objects.back().name + "'");
    }
  }
  if (const YAML::Node sections = root["sections"]) {
    if (!sections.IsSequence()) r.fail(sections, "sections", "expected a list");
    for (std::size_t i = 0; i < sections.size(); ++i) {
      w.sections.push_back(readSection(r, sections[i], "sections[" + std::to_string(i) + "]"));
    }
  }
  const double half = 0.5 * w.ground_size_m;
  if (std::abs(p[0]) > half || std::abs(p[1]) > half) {
    r.fail(start["position_m"], "robot_start.position_m", "outside the ground");
  }
  // The budgets, before anything is built from the description (world_limits.hpp).
  try {
    checkWorldLimits(w);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("world file " + source + ": " + e.what());
  }
  return w;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string resolveWorldPath(const std::string& path_or_name) {
  if (path_or_name.empty()) throw std::runtime_error("world name is empty");
  if (endsWith(path_or_name, ".yaml") || path_or_name.find('/') != std::string::npos) {
    return path_or_name;
  }
  std::vector<std::string> dirs;
  if (const char* d = std::getenv("HAPTIC_EXPLORATION_WORLDS_DIR")) dirs.emplace_back(d);
  if (const char* d = std::getenv("HAPTIC_EXPLORATION_DATA_DIR")) {
    dirs.push_back(std::string(d) + "/worlds");
  }
#ifdef HAPTIC_EXPLORATION_SOURCE_DIR
  dirs.push_back(std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/worlds");
#endif
#ifdef HAPTIC_EXPLORATION_SHARE_DIR
  dirs.push_back(std::string(HAPTIC_EXPLORATION_SHARE_DIR) + "/worlds");
#endif
  dirs.emplace_back("worlds");
  std::string tried;
  for (const auto& dir : dirs) {
    const std::string candidate = dir + "/" + path_or_name + ".yaml";
    if (std::ifstream(candidate).good()) return candidate;
    tried += "\n  " + candidate;
  }
  throw std::runtime_error("world '" + path_or_name + "' not found; tried:" + tried);
}

WorldDescription loadWorldFromString(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error("world file " + source_name + ": line " +
                             std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return parse(root, source_name);
}

WorldDescription loadWorld(const std::string& path_or_name) {
  const std::string path = resolveWorldPath(path_or_name);
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::runtime_error("world file " + path + ": is a directory, not a YAML file");
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("world file " + path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (buffer.str().find_first_not_of(" \t\r\n") == std::string::npos) {
    throw std::runtime_error("world file " + path + ": is empty");
  }
  WorldDescription w = loadWorldFromString(buffer.str(), path);
  w.source_path = path;
  if (w.name.empty()) {
    std::string stem = path.substr(path.find_last_of('/') + 1);
    if (endsWith(stem, ".yaml")) stem.resize(stem.size() - 5);
    w.name = stem;
  }
  return w;
}

}  // namespace haptic_exploration::world
