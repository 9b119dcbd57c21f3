// A reference for the arm validity checks that shares no code with the library: it reads the
// arm and obstacle files itself (a few keys, line by line), places the links by forward
// kinematics written out here from the files' numbers, and decides collisions with exact
// closed-set polygon tests (segment intersection by orientation signs, point in polygon by
// crossing number with the boundary counted as inside). Nothing from dmg/ is included.
//
// The bodies are the ones include/dmg/arm/arm_body.hpp describes, restated here:
//  * every link is the rectangle of width w along the segment between its two nodes;
//  * revolute arm: link i runs from joint i to joint i + 1; link i + 1 turns against link i at
//    joint i + 1, and the two collide when their parts farther than c (the joint clearance,
//    the link width by default) from that joint share a point; links two or more apart collide
//    when their rectangles share a point;
//  * binary VGT module: base nodes B_L = (0, s/2), B_R = (0, −s/2) in the module's frame,
//    T_L on the circles (B_L, q1) and (B_R, q3) with x > 0, T_R on the circles (B_R, q2) and
//    (T_L, s) on the far side of B_R → T_L from B_L; links B_L–T_L, B_R–T_R, B_R–T_L, T_L–T_R
//    and, on the first module, B_L–B_R; the next frame's origin is the midpoint of T_L T_R and
//    its y axis points from T_R to T_L; q_k = l_max when bit k − 1 of the state is set, else
//    l_min; links sharing a node are exempt from the self-collision check, others collide when
//    their rectangles share a point.
// Obstacles are the polygon world's outer rings (the test's worlds have no holes; a hole is
// refused, so a world with one cannot be compared silently wrongly).
//
// Sign tests in doubles: a configuration within ~1e-15 m of touching could be misjudged; the
// tests draw configurations at random, which touch with probability zero.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dmg::test::armref {

struct P {
  double x, y;
};
using Ring = std::vector<P>;

// ---- reading -------------------------------------------------------------------------------

/// The numbers in "[a, b, [c, d]]" (brackets and commas ignored).
inline std::vector<double> numbersIn(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  std::istringstream in(t);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

/// "key: value" of a flat YAML file (comments dropped); throws when missing.
inline std::string valueOf(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string k = line.substr(0, colon);
    k.erase(0, k.find_first_not_of(" \t"));
    k.erase(k.find_last_not_of(" \t") + 1);
    if (k == key) return line.substr(colon + 1);
  }
  throw std::runtime_error(path + ": no key '" + key + "'");
}

inline double numberOf(const std::string& path, const std::string& key) {
  const std::vector<double> v = numbersIn(valueOf(path, key));
  if (v.size() != 1) throw std::runtime_error(path + ": key '" + key + "' is not one number");
  return v[0];
}

/// The outer rings of a polygon world file (one "- outer: [[x, y], ...]" line each).
inline std::vector<Ring> readObstacles(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Ring> rings;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    if (line.find("holes") != std::string::npos)
      throw std::runtime_error(path + ": holes are not read here");
    const std::size_t k = line.find("outer:");
    if (k == std::string::npos) continue;
    const std::vector<double> v = numbersIn(line.substr(k + 6));
    if (v.size() < 6 || v.size() % 2) throw std::runtime_error(path + ": bad ring: " + line);
    Ring r;
    for (std::size_t i = 0; i < v.size(); i += 2) r.push_back({v[i], v[i + 1]});
    rings.push_back(r);
  }
  return rings;
}

// ---- exact closed-set predicates ----------------------------------------------------------

inline double orient(const P& a, const P& b, const P& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// c on the closed segment ab, given orient(a, b, c) == 0.
inline bool withinBox(const P& a, const P& b, const P& c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

/// The closed segments ab and cd share a point.
inline bool segmentsMeet(const P& a, const P& b, const P& c, const P& d) {
  // Their boxes must overlap (necessary, and exact): without this, rounding can make the sign
  // test below see two disjoint, nearly collinear segments (the long sides of two straight
  // links' kept parts, 2c apart) as crossing.
  if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
      std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y))
    return false;
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c),
               d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && withinBox(c, d, a)) || (d2 == 0 && withinBox(c, d, b)) ||
         (d3 == 0 && withinBox(a, b, c)) || (d4 == 0 && withinBox(a, b, d));
}

/// p in the closed polygon `r` (boundary included; crossing number inside).
inline bool inside(const Ring& r, const P& p) {
  bool odd = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    const P &a = r[j], &b = r[i];
    if (orient(a, b, p) == 0 && withinBox(a, b, p)) return true;
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) odd = !odd;
    }
  }
  return odd;
}

/// The closed polygons share a point: an edge of one meets an edge of the other, or (no edge
/// meeting) one lies inside the other, which a vertex decides.
inline bool ringsMeet(const Ring& a, const Ring& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segmentsMeet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return inside(b, a[0]) || inside(a, b[0]);
}

/// The rectangle of width w along the part [t0, t1] (metres from a) of the segment a → b.
inline Ring strip(const P& a, const P& b, double w, double t0, double t1) {
  const double len = std::hypot(b.x - a.x, b.y - a.y), ux = (b.x - a.x) / len,
               uy = (b.y - a.y) / len;
  const double nx = -uy * w / 2, ny = ux * w / 2;
  const P p{a.x + t0 * ux, a.y + t0 * uy}, q{a.x + t1 * ux, a.y + t1 * uy};
  return {{p.x - nx, p.y - ny}, {q.x - nx, q.y - ny}, {q.x + nx, q.y + ny}, {p.x + nx, p.y + ny}};
}

// ---- the arms --------------------------------------------------------------------------------

/// One placed link: its nodes (ids for adjacency) and its rectangle.
struct Link {
  P a, b;
  int na, nb;  ///< node ids
  Ring rect;
};

struct Verdict {
  bool obstacle = false, self = false;
  bool valid() const { return !obstacle && !self; }
};

inline bool hitsObstacles(const std::vector<Link>& links, const std::vector<Ring>& obstacles) {
  for (const Link& l : links)
    for (const Ring& o : obstacles)
      if (ringsMeet(l.rect, o)) return true;
  return false;
}

/// A revolute arm from its file (links, stops), at its base at the origin.
struct RevoluteArm {
  std::vector<double> lengths;
  int stops = 0;
  explicit RevoluteArm(const std::string& path)
      : lengths(numbersIn(valueOf(path, "links"))),
        stops(static_cast<int>(numberOf(path, "stops"))) {
    if (valueOf(path, "type").find("revolute") == std::string::npos)
      throw std::runtime_error(path + ": not revolute");
  }
  /// Joint positions p_0 = base … p_n, link i along the sum of the first i + 1 angles.
  std::vector<P> joints(const std::vector<double>& angles) const {
    std::vector<P> p{{0, 0}};
    double th = 0;
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      th += angles.at(i);
      p.push_back({p.back().x + lengths[i] * std::cos(th), p.back().y + lengths[i] * std::sin(th)});
    }
    return p;
  }
  /// Stop k of a joint is the angle 2πk / stops.
  std::vector<double> anglesOf(const std::vector<int>& k) const {
    std::vector<double> a;
    for (int s : k) a.push_back(2 * 3.14159265358979323846 * s / stops);
    return a;
  }
  /// w: link width; c: joint clearance (<= 0: w).
  Verdict check(const std::vector<double>& angles, const std::vector<Ring>& obstacles, double w,
                double c = 0) const {
    if (c <= 0) c = w;
    const std::vector<P> p = joints(angles);
    std::vector<Link> links;
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
      links.push_back(
          {p[i], p[i + 1], int(i), int(i + 1), strip(p[i], p[i + 1], w, 0, lengths[i])});
    Verdict v;
    v.obstacle = hitsObstacles(links, obstacles);
    for (std::size_t i = 0; i < links.size() && !v.self; ++i)
      for (std::size_t j = i + 1; j < links.size() && !v.self; ++j) {
        if (j == i + 1) {
          // At joint j: link i keeps [0, L_i − c], link j keeps [c, L_j] (nothing when L <= c).
          if (lengths[i] <= c || lengths[j] <= c) continue;
          v.self = ringsMeet(strip(p[i], p[j], w, 0, lengths[i] - c),
                             strip(p[j], p[j + 1], w, c, lengths[j]));
        } else {
          v.self = ringsMeet(links[i].rect, links[j].rect);
        }
      }
    return v;
  }
};

/// A binary VGT arm from its file (modules, l_min, l_max, s), at its base at the origin.
struct VgtArm {
  int modules = 0;
  double lMin = 0, lMax = 0, s = 0;
  explicit VgtArm(const std::string& path)
      : modules(static_cast<int>(numberOf(path, "modules"))),
        lMin(numberOf(path, "l_min")),
        lMax(numberOf(path, "l_max")),
        s(numberOf(path, "s")) {
    if (valueOf(path, "type").find("binary_vgt") == std::string::npos)
      throw std::runtime_error(path + ": not a VGT");
  }
  double length(int state, int bit) const { return (state >> bit) & 1 ? lMax : lMin; }

  /// The point on circles (p0, r0), (p1, r1) to the right of p0 → p1.
  static P rightMeet(const P& p0, double r0, const P& p1, double r1) {
    const double dx = p1.x - p0.x, dy = p1.y - p0.y, d = std::hypot(dx, dy);
    const double a = (r0 * r0 - r1 * r1 + d * d) / (2 * d), h = std::sqrt(r0 * r0 - a * a);
    const double ux = dx / d, uy = dy / d;
    return {p0.x + a * ux + h * uy, p0.y + a * uy - h * ux};
  }

  /// Links at actuator lengths q[m] = {q1, q2, q3} per module; node ids 2k (left), 2k + 1
  /// (right) of level k.
  std::vector<Link> links(const std::vector<std::array<double, 3>>& q, double w) const {
    std::vector<Link> out;
    double ox = 0, oy = 0, th = 0;  // the module's base frame
    auto world = [&](P p) {
      return P{ox + std::cos(th) * p.x - std::sin(th) * p.y,
               oy + std::sin(th) * p.x + std::cos(th) * p.y};
    };
    auto add = [&](P a, P b, int na, int nb) {
      out.push_back({a, b, na, nb, strip(a, b, w, 0, std::hypot(b.x - a.x, b.y - a.y))});
    };
    for (std::size_t m = 0; m < q.size(); ++m) {
      const P bl{0, s / 2}, br{0, -s / 2};
      // T_L: x > 0 is to the right of B_R → B_L (which points along +y).
      const P tl = rightMeet(br, q[m][2], bl, q[m][0]);
      // T_R: to the right of B_R → T_L (B_L is on its left).
      const P tr = rightMeet(br, q[m][1], tl, s);
      const P BL = world(bl), BR = world(br), TL = world(tl), TR = world(tr);
      const int k = static_cast<int>(m);
      if (m == 0) add(BL, BR, 2 * k, 2 * k + 1);
      add(BL, TL, 2 * k, 2 * k + 2);
      add(BR, TR, 2 * k + 1, 2 * k + 3);
      add(BR, TL, 2 * k + 1, 2 * k + 2);
      add(TL, TR, 2 * k + 2, 2 * k + 3);
      // Next frame: origin the midpoint of T_L T_R, y axis T_R → T_L (x axis that turned −90°).
      const double yx = TL.x - TR.x, yy = TL.y - TR.y;
      ox = 0.5 * (TL.x + TR.x), oy = 0.5 * (TL.y + TR.y), th = std::atan2(-yx, yy);
    }
    return out;
  }
  std::vector<std::array<double, 3>> lengthsOf(const std::vector<int>& states) const {
    std::vector<std::array<double, 3>> q;
    for (int st : states) q.push_back({length(st, 0), length(st, 1), length(st, 2)});
    return q;
  }
  Verdict check(const std::vector<std::array<double, 3>>& q, const std::vector<Ring>& obstacles,
                double w) const {
    const std::vector<Link> l = links(q, w);
    Verdict v;
    v.obstacle = hitsObstacles(l, obstacles);
    for (std::size_t i = 0; i < l.size() && !v.self; ++i)
      for (std::size_t j = i + 1; j < l.size() && !v.self; ++j) {
        const bool shared =
            l[i].na == l[j].na || l[i].na == l[j].nb || l[i].nb == l[j].na || l[i].nb == l[j].nb;
        if (!shared) v.self = ringsMeet(l[i].rect, l[j].rect);
      }
    return v;
  }
};

}  // namespace dmg::test::armref
