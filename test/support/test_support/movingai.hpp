#pragma once
// Reader of the MovingAI grid benchmark files (movingai.com/benchmarks/formats.html), shared by
// test/planning/movingai_test.cpp and bench/movingai_bench.cpp.
//  - `.map`: "type octile", "height H", "width W", "map", then H rows of W characters; '.', 'G'
//    and 'S' are passable, every other character ('@', 'O', 'T', 'W') is not.
//  - `.scen`: "version 1", then one scenario a line: bucket, map name, width, height, start x,
//    start y, goal x, goal y, optimal length (octile, 8-connected, no corner cutting).
// x is the column and y the row of the file (row 0 first); CellIndex{x, y} uses them as they are.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"

namespace haptic_exploration {
namespace movingai {

struct Map {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> open;  // row-major, 1 = passable

  bool passable(CellIndex c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height &&
           open[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(c.x)] != 0;
  }
};

struct Scenario {
  int bucket = 0;
  CellIndex start{};
  CellIndex goal{};
  double optimal_length = 0.0;
  // Half a unit of the last decimal the file prints (older files print 5 decimals, e.g.
  // 3.41421), at least 1e-5: the bar a computed length is held to.
  double tolerance = 1e-5;
};

inline std::string stripCarriageReturn(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

/// @throw std::runtime_error naming the file and what is wrong.
inline Map loadMap(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("movingai: cannot open map " + path);
  Map map;
  map.name = path.substr(path.find_last_of('/') + 1);
  std::string line;
  std::string key;
  for (int header = 0; header < 4; ++header) {
    if (!std::getline(in, line)) throw std::runtime_error("movingai: " + path + ": short header");
    std::istringstream fields(stripCarriageReturn(line));
    fields >> key;
    if (key == "height") fields >> map.height;
    if (key == "width") fields >> map.width;
  }
  if (key != "map" || map.width <= 0 || map.height <= 0) {
    throw std::runtime_error("movingai: " + path + ": bad header (type, height, width, map)");
  }
  map.open.assign(static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height), 0);
  for (int y = 0; y < map.height; ++y) {
    if (!std::getline(in, line)) throw std::runtime_error("movingai: " + path + ": short map");
    line = stripCarriageReturn(line);
    if (static_cast<int>(line.size()) < map.width) {
      throw std::runtime_error("movingai: " + path + ": row " + std::to_string(y) +
                               " is shorter than the width");
    }
    for (int x = 0; x < map.width; ++x) {
      const char c = line[static_cast<std::size_t>(x)];
      map.open[static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width) +
               static_cast<std::size_t>(x)] = (c == '.' || c == 'G' || c == 'S') ? 1 : 0;
    }
  }
  return map;
}

/// @throw std::runtime_error naming the file and line that is wrong.
inline std::vector<Scenario> loadScenarios(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("movingai: cannot open scenarios " + path);
  std::string line;
  if (!std::getline(in, line) || stripCarriageReturn(line).rfind("version", 0) != 0) {
    throw std::runtime_error("movingai: " + path + ": the first line must be 'version ...'");
  }
  std::vector<Scenario> out;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    line = stripCarriageReturn(line);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream fields(line);
    Scenario s;
    std::string map_name, length;
    int width = 0, height = 0;
    if (!(fields >> s.bucket >> map_name >> width >> height >> s.start.x >> s.start.y >> s.goal.x >>
          s.goal.y >> length)) {
      throw std::runtime_error("movingai: " + path + ":" + std::to_string(number) +
                               ": expected 9 fields");
    }
    s.optimal_length = std::stod(length);
    const std::size_t dot = length.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(length.size() - dot - 1);
    s.tolerance = std::max(1e-5, 0.5 * std::pow(10.0, -decimals) + 1e-12);
    out.push_back(s);
  }
  return out;
}

}  // namespace movingai
}  // namespace haptic_exploration
