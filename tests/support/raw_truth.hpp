// The raw truth of the soundness tests (tests/ompl/se2/test_soundness_raw.cpp: states;
// test_path_soundness_raw.cpp: resampled planned paths): "the robot at (x, y, θ) touches the
// obstacles", decided from the raw files with readers and predicates of its own.
//
// Why it shares no code with the library: it reads the raw files itself (the .cfg, ROS map
// YAML + PGM, polygon world YAML, robot YAML) with its own small parsers and decides contact
// with its own exact predicates, so a bug in the library's readers, its union, its rasterizer,
// its exact 2-D check, its FCL wrapper or Boost.Geometry cannot hide behind an identical bug
// in the reference. The twins of library code here (INI/YAML/PGM reading, winding numbers,
// segment tests) are intended: the reference must not share code with what it checks. So this
// header includes nothing from dmg/, and must not.
//
// The truth, for closed sets (touching counts):
//   collides ⇔ a robot edge meets an obstacle boundary edge (segment–segment, collinear
//              overlap included) || a robot vertex lies in the obstacles (winding number with
//              the non-zero rule, holes subtracted; for ROS maps: inside a closed obstacle
//              pixel square) || an obstacle boundary vertex lies in the robot.
// Two closed planar regions meet iff their boundaries meet or one holds a point of the other,
// and when the boundaries do not meet each connected piece of one lies wholly inside or
// outside the other, so one vertex per piece decides; every boundary vertex is tested anyway.
// Orientation signs are computed in doubles: a state within ~1e-15 m of touching could be
// misjudged.
//
// What it reads: polygon robots in YAML (`type: polygon`); ROS map YAML with a P5/P2 PGM
// (Nav2's trinary, scale and raw modes, unknown counted as obstacle, as the library's
// default) and polygon world YAML (`polygons:` with outer rings and holes). A COLLADA world
// or robot, or a robot of another type, gives a skip reason (RawProblem::skip); an image that
// is not a PGM is an error. Nothing is guessed at.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace dmg::test::raw {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// ---- raw geometry: the exact predicates of the truth ------------------------------------

struct Pt {
  double x, y;
};
using Ring = std::vector<Pt>;

struct Box {
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  void add(Pt p) {
    minX = std::min(minX, p.x), minY = std::min(minY, p.y);
    maxX = std::max(maxX, p.x), maxY = std::max(maxY, p.y);
  }
  bool overlaps(const Box& o) const {
    return minX <= o.maxX && o.minX <= maxX && minY <= o.maxY && o.minY <= maxY;
  }
  bool contains(Pt p) const { return minX <= p.x && p.x <= maxX && minY <= p.y && p.y <= maxY; }
};

inline double orient(Pt o, Pt a, Pt b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// p on the closed segment ab, given that o, a, b are collinear.
inline bool withinBox(Pt a, Pt b, Pt p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

/// Closed segments ab and cd share a point (proper crossing, an endpoint on the other segment,
/// or collinear overlap).
inline bool segmentsMeet(Pt a, Pt b, Pt c, Pt d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && withinBox(c, d, a)) || (d2 == 0 && withinBox(c, d, b)) ||
         (d3 == 0 && withinBox(a, b, c)) || (d4 == 0 && withinBox(a, b, d));
}

inline bool onRing(const Ring& r, Pt p) {
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const Pt a = r[i], b = r[(i + 1) % n];
    if (orient(a, b, p) == 0 && withinBox(a, b, p)) return true;
  }
  return false;
}

/// Winding number of the closed ring r around p (p not on r).
inline int winding(const Ring& r, Pt p) {
  int w = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const Pt a = r[i], b = r[(i + 1) % n];
    if (a.y <= p.y) {
      if (b.y > p.y && orient(a, b, p) > 0) ++w;
    } else if (b.y <= p.y && orient(a, b, p) < 0) {
      --w;
    }
  }
  return w;
}

/// The closed region a ring encloses by the non-zero rule.
inline bool ringHolds(const Ring& r, Pt p) { return onRing(r, p) || winding(r, p) != 0; }

struct RawPolygon {
  Ring outer;
  std::vector<Ring> holes;
  Box box;
};

/// The closure of (outer minus holes): a point on any ring counts, which is right when every
/// hole lies inside its outer ring and holes do not cross (checked when the world is read).
inline bool polygonHolds(const RawPolygon& poly, Pt p) {
  if (!poly.box.contains(p)) return false;
  if (onRing(poly.outer, p)) return true;
  for (const Ring& h : poly.holes)
    if (onRing(h, p)) return true;
  if (winding(poly.outer, p) == 0) return false;
  for (const Ring& h : poly.holes)
    if (winding(h, p) != 0) return false;
  return true;
}

// ---- raw files -------------------------------------------------------------------------

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

inline std::string unquote(std::string s) {
  s = trim(s);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    s = s.substr(1, s.size() - 2);
  return s;
}

inline double number(const std::string& text, const std::string& what) {
  const std::string t = unquote(text);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
    throw std::runtime_error(what + ": expected a number, got '" + t + "'");
  return v;
}

/// [problem] of an OMPL.app .cfg: key → value (';' and '#' start comments).
inline std::map<std::string, std::string> readCfgProblem(const std::string& path) {
  std::istringstream in(readText(path));
  std::map<std::string, std::string> keys;
  std::string line, section;
  while (std::getline(in, line)) {
    line = trim(line.substr(0, line.find_first_of(";#")));
    if (line.empty()) continue;
    if (line.front() == '[') {
      section = trim(line.substr(1, line.find(']') - 1));
      continue;
    }
    const auto eq = line.find('=');
    if (section == "problem" && eq != std::string::npos)
      keys[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return keys;
}

/// The YAML subset the bundled files use: top-level `key: value` where the value is a scalar,
/// a flow list (possibly over several lines) or an indented block (kept as text). Comments
/// ('#' to the end of a line) are dropped.
inline std::map<std::string, std::string> readYamlTop(const std::string& path) {
  std::istringstream in(readText(path));
  std::map<std::string, std::string> keys;
  std::string line, current;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    if (trim(line).empty()) continue;
    if (!std::isspace(static_cast<unsigned char>(line[0])) && line[0] != '-') {
      const auto colon = line.find(':');
      if (colon == std::string::npos) throw std::runtime_error(path + ": expected 'key: value'");
      current = trim(line.substr(0, colon));
      keys[current] = line.substr(colon + 1);
    } else {
      if (current.empty()) throw std::runtime_error(path + ": indented text before any key");
      keys[current] += "\n" + line;
    }
  }
  return keys;
}

/// A nested flow list of numbers: [1, [2, 3], ...].
struct Node {
  bool isList = false;
  double value = 0;
  std::vector<Node> items;
};

inline Node parseFlow(const std::string& s, std::size_t& i, const std::string& what) {
  auto skip = [&] {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  };
  skip();
  Node n;
  if (i < s.size() && s[i] == '[') {
    n.isList = true;
    ++i;
    skip();
    if (i < s.size() && s[i] == ']') return ++i, n;
    while (true) {
      n.items.push_back(parseFlow(s, i, what));
      skip();
      if (i < s.size() && s[i] == ',') {
        ++i;
      } else if (i < s.size() && s[i] == ']') {
        ++i;
        return n;
      } else {
        throw std::runtime_error(what + ": expected ',' or ']' in a flow list");
      }
    }
  }
  const std::size_t start = i;
  while (i < s.size() && s[i] != ',' && s[i] != ']' && s[i] != '[') ++i;
  n.value = number(s.substr(start, i - start), what);
  return n;
}

inline Node parseFlowAll(const std::string& s, const std::string& what) {
  std::size_t i = 0;
  Node n = parseFlow(s, i, what);
  if (!trim(s.substr(i)).empty()) throw std::runtime_error(what + ": text after the flow list");
  return n;
}

inline Ring ringOf(const Node& n, const std::string& what) {
  Ring r;
  if (!n.isList) throw std::runtime_error(what + ": expected a list of points");
  for (const Node& p : n.items) {
    if (!p.isList || p.items.size() != 2 || p.items[0].isList || p.items[1].isList)
      throw std::runtime_error(what + ": expected [x, y]");
    r.push_back({p.items[0].value, p.items[1].value});
  }
  if (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
  if (r.size() < 3) throw std::runtime_error(what + ": fewer than 3 points");
  return r;
}

/// `polygons:` as a block list of {outer: [...], holes: [[...], ...]} items (flow lists).
inline std::vector<RawPolygon> readPolygonWorld(const std::string& path) {
  const auto top = readYamlTop(path);
  const auto it = top.find("polygons");
  if (it == top.end()) throw std::runtime_error(path + ": no polygons");
  // Split the block at item markers ("- "), then each item at its keys.
  std::vector<std::string> items;
  std::istringstream in(it->second);
  std::string line;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '-') {
      items.push_back(t.substr(1));
    } else {
      if (items.empty()) throw std::runtime_error(path + ": polygons: expected '- outer:'");
      items.back() += "\n" + t;
    }
  }
  std::vector<RawPolygon> polys;
  for (const std::string& item : items) {
    RawPolygon poly;
    const auto o = item.find("outer:"), h = item.find("holes:");
    if (o == std::string::npos) throw std::runtime_error(path + ": a polygon without outer");
    const std::string what = path + ": polygon " + std::to_string(polys.size());
    const std::size_t oEnd = h != std::string::npos && h > o ? h : item.size();
    if (!trim(item.substr(0, o)).empty() ||
        (h != std::string::npos && h < o && !trim(item.substr(0, h)).empty()))
      throw std::runtime_error(what + ": unexpected text (the truth reads outer and holes)");
    poly.outer = ringOf(parseFlowAll(item.substr(o + 6, oEnd - o - 6), what), what + " outer");
    if (h != std::string::npos) {
      const std::size_t hEnd = o > h ? o : item.size();
      const Node holes = parseFlowAll(item.substr(h + 6, hEnd - h - 6), what + " holes");
      if (!holes.isList) throw std::runtime_error(what + ": holes: expected a list of rings");
      for (const Node& ring : holes.items) poly.holes.push_back(ringOf(ring, what + " hole"));
    }
    for (const Pt& p : poly.outer) poly.box.add(p);
    polys.push_back(std::move(poly));
  }
  return polys;
}

/// P5 (binary) or P2 (ASCII) PGM: width, height, maxval and the samples, row 0 at the top.
struct Pgm {
  int width = 0, height = 0, maxval = 0;
  std::vector<int> samples;
};

inline Pgm readPgm(const std::string& path) {
  const std::string d = readText(path);
  std::size_t i = 0;
  auto token = [&] {
    while (i < d.size()) {
      if (std::isspace(static_cast<unsigned char>(d[i]))) {
        ++i;
      } else if (d[i] == '#') {
        while (i < d.size() && d[i] != '\n') ++i;
      } else {
        break;
      }
    }
    const std::size_t s = i;
    while (i < d.size() && !std::isspace(static_cast<unsigned char>(d[i])) && d[i] != '#') ++i;
    return d.substr(s, i - s);
  };
  const std::string magic = token();
  if (magic != "P5" && magic != "P2")
    throw std::runtime_error(path + ": the truth reads P5/P2 PGM only, got " + magic);
  Pgm g;
  g.width = std::stoi(token());
  g.height = std::stoi(token());
  g.maxval = std::stoi(token());
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  g.samples.resize(n);
  if (magic == "P2") {
    for (std::size_t k = 0; k < n; ++k) g.samples[k] = std::stoi(token());
    return g;
  }
  ++i;  // the single whitespace byte after maxval
  const std::size_t bytes = g.maxval > 255 ? 2 : 1;
  if (d.size() < i + n * bytes) throw std::runtime_error(path + ": truncated");
  for (std::size_t k = 0; k < n; ++k) {
    const auto b0 = static_cast<unsigned char>(d[i + k * bytes]);
    g.samples[k] = bytes == 1 ? b0 : b0 * 256 + static_cast<unsigned char>(d[i + 2 * k + 1]);
  }
  return g;
}

/// A ROS map read by Nav2's rules (as dmg/io/world.hpp states them): shade = sample / maxval,
/// occ = negate ? shade : 1 − shade; trinary: occ > occupied_thresh → occupied,
/// occ < free_thresh → free, else unknown; scale: occupied iff occ > occupied_thresh (a PGM
/// has no alpha); raw: v = round(255 · shade), 100 → occupied, > 100 → unknown. Unknown
/// counts as obstacle (the library's default). Samples are read as v / maxval; the bundled
/// images have maxval 255, where that is also the library's 8-bit value.
struct RawMap {
  int width = 0, height = 0;
  double resolution = 0, originX = 0, originY = 0, yaw = 0;
  std::vector<std::uint8_t> obstacle;  ///< row 0 = top of the image
  bool at(int col, int rowFromBottom) const {
    if (col < 0 || col >= width || rowFromBottom < 0 || rowFromBottom >= height) return false;
    return obstacle[static_cast<std::size_t>(height - 1 - rowFromBottom) * width + col] != 0;
  }
  /// Image-local (metres from the lower-left corner, along the image axes) → world.
  Pt toWorld(double lx, double ly) const {
    return {originX + std::cos(yaw) * lx - std::sin(yaw) * ly,
            originY + std::sin(yaw) * lx + std::cos(yaw) * ly};
  }
  Pt toLocal(Pt p) const {
    const double dx = p.x - originX, dy = p.y - originY;
    return {std::cos(yaw) * dx + std::sin(yaw) * dy, -std::sin(yaw) * dx + std::cos(yaw) * dy};
  }
};

inline RawMap readRosMap(const std::string& path, const std::map<std::string, std::string>& keys) {
  auto get = [&](const char* k) {
    const auto it = keys.find(k);
    if (it == keys.end()) throw std::runtime_error(path + ": no " + k);
    return trim(it->second);
  };
  RawMap m;
  m.resolution = number(get("resolution"), path + ": resolution");
  const Node origin = parseFlowAll(get("origin"), path + ": origin");
  if (!origin.isList || origin.items.size() != 3) throw std::runtime_error(path + ": origin");
  m.originX = origin.items[0].value, m.originY = origin.items[1].value;
  m.yaw = origin.items[2].value;
  const double occThresh = number(get("occupied_thresh"), path + ": occupied_thresh");
  const double freeThresh = number(get("free_thresh"), path + ": free_thresh");
  bool negate = false;
  if (keys.count("negate")) {
    const std::string n = unquote(get("negate"));
    negate = n == "1" || n == "true";
  }
  const std::string mode = keys.count("mode") ? unquote(get("mode")) : "trinary";
  const Pgm img = readPgm((fs::path(path).parent_path() / unquote(get("image"))).string());
  m.width = img.width, m.height = img.height;
  m.obstacle.resize(img.samples.size());
  for (std::size_t k = 0; k < img.samples.size(); ++k) {
    const double shade = static_cast<double>(img.samples[k]) / img.maxval;
    const double occ = negate ? shade : 1 - shade;
    bool obstacle = false;
    if (mode == "trinary") {
      obstacle = occ > occThresh || occ >= freeThresh;  // occupied or unknown
    } else if (mode == "scale") {
      obstacle = occ > occThresh;
    } else if (mode == "raw") {
      obstacle = std::lround(shade * 255) >= 100;  // 100 occupied, above unknown
    } else {
      throw std::runtime_error(path + ": mode " + mode);
    }
    m.obstacle[k] = obstacle;
  }
  return m;
}

struct RawRobot {
  Ring points;  ///< body frame
  double radius = 0;
};

/// `type: polygon` robots; other types are reported by the caller (empty points).
inline RawRobot readRobot(const std::string& path, std::string* skipReason) {
  RawRobot r;
  if (fs::path(path).extension() != ".yaml" && fs::path(path).extension() != ".yml") {
    *skipReason = path + ": the truth reads YAML robots only";
    return r;
  }
  const auto keys = readYamlTop(path);
  const std::string type = keys.count("type") ? unquote(keys.at("type")) : "";
  if (type != "polygon") {
    *skipReason = path + ": robot type '" + type + "' (the truth reads polygon robots only)";
    return r;
  }
  r.points = ringOf(parseFlowAll(keys.at("points"), path + ": points"), path + ": points");
  for (const Pt& p : r.points) r.radius = std::max(r.radius, std::hypot(p.x, p.y));
  return r;
}

// ---- the truth -------------------------------------------------------------------------

struct Segment {
  Pt a, b;
  Box box;
};

/// Obstacles as closed sets with their boundary edges bucketed on a uniform grid.
class Truth {
 public:
  /// Scratch space of one thread: a stamp per edge, so each candidate edge is tested once.
  struct Scratch {
    std::vector<std::uint32_t> stamp;
    std::uint32_t generation = 0;
    unsigned thread = 0;  ///< which worker of parallelFor owns it
  };

  Truth(std::vector<RawPolygon> polygons, std::unique_ptr<RawMap> map, RawRobot robot)
      : polygons_(std::move(polygons)), map_(std::move(map)), robot_(std::move(robot)) {
    if (map_) {
      // The boundary of a union of closed squares: the sides of obstacle pixels whose
      // neighbour across the side is not an obstacle (or lies outside the image).
      const double h = map_->resolution;
      for (int r = 0; r < map_->height; ++r)
        for (int c = 0; c < map_->width; ++c) {
          if (!map_->at(c, r)) continue;
          const double x0 = c * h, y0 = r * h, x1 = (c + 1) * h, y1 = (r + 1) * h;
          if (!map_->at(c, r - 1)) addEdge(map_->toWorld(x0, y0), map_->toWorld(x1, y0));
          if (!map_->at(c + 1, r)) addEdge(map_->toWorld(x1, y0), map_->toWorld(x1, y1));
          if (!map_->at(c, r + 1)) addEdge(map_->toWorld(x1, y1), map_->toWorld(x0, y1));
          if (!map_->at(c - 1, r)) addEdge(map_->toWorld(x0, y1), map_->toWorld(x0, y0));
        }
    } else {
      checkHoles();
      for (const RawPolygon& p : polygons_) {
        addRing(p.outer);
        for (const Ring& hole : p.holes) addRing(hole);
      }
    }
    Box all;
    for (const Segment& s : edges_) all.add(s.a), all.add(s.b);
    // Buckets about the robot's radius wide: a placed robot spans a few of them, and each
    // holds few edges. At most 1024 per side so that huge worlds stay small in memory.
    bucket_ =
        std::max({robot_.radius, (all.maxX - all.minX) / 1024, (all.maxY - all.minY) / 1024, 1e-9});
    bx0_ = all.minX, by0_ = all.minY;
    nx_ = static_cast<int>((all.maxX - all.minX) / bucket_) + 1;
    ny_ = static_cast<int>((all.maxY - all.minY) / bucket_) + 1;
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    polyCells_.resize(cells_.size());
    for (std::size_t k = 0; k < edges_.size(); ++k)
      forCells(edges_[k].box, [&](std::size_t c) { cells_[c].push_back(k); });
    for (std::size_t k = 0; k < polygons_.size(); ++k)
      forCells(polygons_[k].box, [&](std::size_t c) { polyCells_[c].push_back(k); });
  }

  const std::vector<Segment>& edges() const { return edges_; }
  double robotRadius() const { return robot_.radius; }

  /// The closed obstacle set holds p.
  bool obstacleHolds(Pt p) const {
    if (map_) {
      const Pt l = map_->toLocal(p);
      const double u = l.x / map_->resolution, v = l.y / map_->resolution;
      const int c = static_cast<int>(std::floor(u)), r = static_cast<int>(std::floor(v));
      // On a pixel side (u or v integral) the closed squares on both sides hold p.
      const bool su = u == std::floor(u), sv = v == std::floor(v);
      return map_->at(c, r) || (su && map_->at(c - 1, r)) || (sv && map_->at(c, r - 1)) ||
             (su && sv && map_->at(c - 1, r - 1));
    }
    const int cx = static_cast<int>(std::floor((p.x - bx0_) / bucket_));
    const int cy = static_cast<int>(std::floor((p.y - by0_) / bucket_));
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return false;
    for (std::size_t k : polyCells_[static_cast<std::size_t>(cy) * nx_ + cx])
      if (polygonHolds(polygons_[k], p)) return true;
    return false;
  }

  /// The robot placed at (x, y, θ) shares a point with the obstacles.
  bool collides(double x, double y, double theta, Scratch& scratch) const {
    const double c = std::cos(theta), s = std::sin(theta);
    Ring placed(robot_.points.size());
    Box box;
    for (std::size_t i = 0; i < placed.size(); ++i) {
      const Pt q = robot_.points[i];
      placed[i] = {x + c * q.x - s * q.y, y + s * q.x + c * q.y};
      box.add(placed[i]);
    }
    for (const Pt& p : placed)
      if (obstacleHolds(p)) return true;
    if (scratch.stamp.size() != edges_.size()) scratch.stamp.assign(edges_.size(), 0);
    if (++scratch.generation == 0) {
      std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
      scratch.generation = 1;
    }
    bool hit = false;
    forCells(box, [&](std::size_t cell) {
      if (hit) return;
      for (std::size_t k : cells_[cell]) {
        if (scratch.stamp[k] == scratch.generation) continue;
        scratch.stamp[k] = scratch.generation;
        const Segment& e = edges_[k];
        if (!e.box.overlaps(box)) continue;
        for (std::size_t i = 0, n = placed.size(); i < n && !hit; ++i)
          hit = segmentsMeet(placed[i], placed[(i + 1) % n], e.a, e.b);
        if (hit || ringHolds(placed, e.a)) {
          hit = true;
          return;
        }
      }
    });
    return hit;
  }

 private:
  void addEdge(Pt a, Pt b) {
    Segment s{a, b, {}};
    s.box.add(a), s.box.add(b);
    edges_.push_back(s);
  }
  void addRing(const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) addEdge(r[i], r[(i + 1) % r.size()]);
  }
  /// polygonHolds() counts hole edges as obstacle: right only when each hole lies inside its
  /// outer ring and no two of the polygon's rings cross. Refuse anything else rather than
  /// judge it wrongly.
  void checkHoles() const {
    for (std::size_t k = 0; k < polygons_.size(); ++k) {
      const RawPolygon& p = polygons_[k];
      std::vector<const Ring*> rings{&p.outer};
      for (const Ring& h : p.holes) {
        rings.push_back(&h);
        for (const Pt& q : h)
          if (onRing(p.outer, q) || winding(p.outer, q) == 0)
            throw std::runtime_error("polygon " + std::to_string(k) +
                                     ": a hole vertex not strictly inside the outer ring");
      }
      for (std::size_t i = 0; i < rings.size(); ++i)
        for (std::size_t j = i + 1; j < rings.size(); ++j)
          for (std::size_t a = 0; a < rings[i]->size(); ++a)
            for (std::size_t b = 0; b < rings[j]->size(); ++b)
              if (segmentsMeet((*rings[i])[a], (*rings[i])[(a + 1) % rings[i]->size()],
                               (*rings[j])[b], (*rings[j])[(b + 1) % rings[j]->size()]))
                throw std::runtime_error("polygon " + std::to_string(k) + ": rings meet");
    }
  }
  template <class F>
  void forCells(const Box& b, F f) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((b.minX - bx0_) / bucket_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.minY - by0_) / bucket_)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.maxX - bx0_) / bucket_)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((b.maxY - by0_) / bucket_)));
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) f(static_cast<std::size_t>(cy) * nx_ + cx);
  }

  std::vector<RawPolygon> polygons_;
  std::unique_ptr<RawMap> map_;
  RawRobot robot_;
  std::vector<Segment> edges_;
  double bucket_ = 1, bx0_ = 0, by0_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> cells_, polyCells_;
};

struct RawProblem {
  std::unique_ptr<Truth> truth;
  Box volume;
  std::string skip;  ///< non-empty: why the truth cannot judge this problem
};

inline RawProblem readRawProblem(const std::string& cfg) {
  RawProblem p;
  const auto keys = readCfgProblem(cfg);
  const fs::path dir = fs::path(cfg).parent_path();
  auto get = [&](const char* k) {
    const auto it = keys.find(k);
    if (it == keys.end()) throw std::runtime_error(cfg + ": no " + std::string(k));
    return it->second;
  };
  p.volume.add(
      {number(get("volume.min.x"), "volume.min.x"), number(get("volume.min.y"), "volume.min.y")});
  p.volume.add(
      {number(get("volume.max.x"), "volume.max.x"), number(get("volume.max.y"), "volume.max.y")});
  RawRobot robot = readRobot((dir / get("robot")).string(), &p.skip);
  if (!p.skip.empty()) return p;
  const std::string world = (dir / get("world")).string();
  if (fs::path(world).extension() != ".yaml" && fs::path(world).extension() != ".yml") {
    p.skip = world + ": the truth reads YAML worlds only";
    return p;
  }
  const auto top = readYamlTop(world);
  if (top.count("image")) {
    p.truth =
        std::make_unique<Truth>(std::vector<RawPolygon>{},
                                std::make_unique<RawMap>(readRosMap(world, top)), std::move(robot));
  } else {
    p.truth = std::make_unique<Truth>(readPolygonWorld(world), nullptr, std::move(robot));
  }
  return p;
}

// ---- states ----------------------------------------------------------------------------

struct State {
  double x, y, theta;
};

/// f(i, scratch) for every i in [0, n), split into `threads` contiguous ranges, each run on
/// its own thread with its own Truth::Scratch (scratch.thread = the range's index).
template <class F>
void parallelFor(std::size_t n, unsigned threads, F f) {
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      Truth::Scratch scratch;
      scratch.thread = t;
      for (std::size_t i = n * t / threads, hi = n * (t + 1) / threads; i < hi; ++i) f(i, scratch);
    });
  for (auto& th : pool) th.join();
}

}  // namespace dmg::test::raw
