// Arm link bodies: placement, shapes and the self-collision of a pair (see the header).
#include "dmg/arm/arm_body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dmg/core/grid.hpp"  // kTwoPi

namespace dmg {

namespace {

// Node ids: level j (the frame after j modules) has left 3j, right 3j + 1, centre 3j + 2.
int leftNode(int level) { return 3 * level; }
int rightNode(int level) { return 3 * level + 1; }
int centreNode(int level) { return 3 * level + 2; }

Point2 place(const Pose2& g, const std::array<double, 2>& p) {
  const auto w = g.apply(p[0], p[1]);
  return {w[0], w[1]};
}

ArmLink makeLink(Point2 a, Point2 b, int shape, std::array<int, 3> nodes, int module) {
  ArmLink l;
  l.a = a;
  l.b = b;
  l.pose = Pose2{a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
  l.shape = shape;
  l.nodes = nodes;
  l.module = module;
  return l;
}

}  // namespace

// The pieces of `l` farther than c along its axis from the joint, a point of its axis: [0, s − c]
// and [s + c, len] (s the joint's position along l), those of positive length. Returns how many.
int linkPartsAwayFromJoint(const ArmLink& l, const Point2& joint, double c, ArmLink piece[2]) {
  const double dx = l.b.x - l.a.x, dy = l.b.y - l.a.y, len = std::hypot(dx, dy);
  if (!(len > 0)) return 0;
  const double ux = dx / len, uy = dy / len;
  const double s = (joint.x - l.a.x) * ux + (joint.y - l.a.y) * uy;
  auto at = [&](double t) { return Point2{l.a.x + t * ux, l.a.y + t * uy}; };
  int n = 0;
  if (s - c > 0) piece[n++] = makeLink(l.a, at(s - c), l.shape, l.nodes, l.module);
  if (s + c < len) piece[n++] = makeLink(at(s + c), l.b, l.shape, l.nodes, l.module);
  return n;
}

ArmBody::ArmBody(const Arm& arm, const ArmBodyOptions& options) : arm_(arm), options_(options) {
  if (!(std::isfinite(options.linkWidth) && options.linkWidth > 0))
    throw std::invalid_argument("arm body: link width must be finite and > 0");
  if (!std::isfinite(options.jointClearance))
    throw std::invalid_argument("arm body: joint clearance must be finite");
  if (options_.jointClearance <= 0) options_.jointClearance = options_.linkWidth;
  for (const ArmSegment& seg : arm.segments) {
    std::vector<VgtNodes> nodes;
    std::vector<int> shapes;
    if (seg.type() == ArmSegment::Type::BinaryVgt) {
      for (int s = 0; s < 8; ++s) nodes.push_back(seg.vgtNodes(s));
      shapes = {shapeOf(seg.lMin()), shapeOf(seg.lMax()), shapeOf(seg.s())};
    } else {
      for (double L : seg.links()) shapes.push_back(L > 0 ? shapeOf(L) : -1);
    }
    nodes_.push_back(std::move(nodes));
    shapes_.push_back(std::move(shapes));
  }
}

int ArmBody::shapeOf(double length) {
  for (std::size_t i = 0; i < lengths_.size(); ++i)
    if (std::fabs(lengths_[i] - length) <= 1e-12 * std::max(1.0, length))
      return static_cast<int>(i);
  lengths_.push_back(length);
  return static_cast<int>(lengths_.size()) - 1;
}

std::vector<Pose2> ArmBody::frames(const std::vector<int>& states) const {
  std::vector<Pose2> f = arm_.frames(states);
  for (Pose2& g : f) g = options_.base * g;
  return f;
}

std::vector<ArmLink> ArmBody::links(const std::vector<int>& states) const {
  return build(states, frames(states), -1, nullptr, nullptr);
}

std::vector<Pose2> ArmBody::frames(const ArmPosture& posture) const {
  std::vector<Pose2> f = posture.frames;
  for (Pose2& g : f) g = options_.base * g;  // as frames(states)
  return f;
}

std::vector<ArmLink> ArmBody::links(const ArmPosture& posture) const {
  const auto modules = static_cast<std::size_t>(arm_.modules());
  if (posture.states.size() != modules || posture.frames.size() != modules + 1)
    throw std::invalid_argument("arm body: a posture needs " + std::to_string(modules) +
                                " module states and " + std::to_string(modules + 1) + " frames");
  return build(posture.states, frames(posture), -1, nullptr, nullptr);
}

std::vector<ArmLink> ArmBody::linksBetween(const std::vector<int>& states, int module, int target,
                                           double t, std::vector<Pose2>* framesOut) const {
  if (module < 0 || static_cast<std::size_t>(module) >= states.size())
    throw std::out_of_range("linksBetween: module " + std::to_string(module) + " out of range");
  if (!(t >= 0 && t <= 1)) throw std::out_of_range("linksBetween: t must be in [0, 1]");
  std::vector<int> to = states;
  to[static_cast<std::size_t>(module)] = target;
  // The ends exactly as the lattice states (the same frames and nodes as links()).
  if (t == 0 || t == 1) {
    const std::vector<int>& s = t == 0 ? states : to;
    std::vector<Pose2> f = frames(s);
    std::vector<ArmLink> out = build(s, f, -1, nullptr, nullptr);
    if (framesOut) *framesOut = std::move(f);
    return out;
  }
  (void)frames(to);  // throws for a bad target
  // The moving module's transform at t; the chain is composed module by module.
  std::size_t si = 0;
  int local = module;
  while (local >= arm_.segments[si].modules()) local -= arm_.segments[si++].modules();
  const ArmSegment& seg = arm_.segments[si];
  const int from = states[static_cast<std::size_t>(module)];
  Pose2 moving;
  VgtNodes nodes;
  std::array<double, 3> q{};
  if (seg.type() == ArmSegment::Type::BinaryVgt) {
    const auto qa = seg.vgtLengths(from), qb = seg.vgtLengths(target);
    for (int k = 0; k < 3; ++k) q[k] = qa[k] + t * (qb[k] - qa[k]);
    nodes = seg.vgtNodesAt(q[0], q[1], q[2]);
    moving = seg.vgtTransformAt(q[0], q[1], q[2]);
  } else {
    const int K = seg.stops();
    const int up = ((target - from) % K + K) % K;
    const int signedStops = up <= K - up ? up : up - K;  // the short way; a tie goes up
    moving = seg.revoluteTransformAt(local, kTwoPi * (from + t * signedStops) / K);
  }
  std::vector<Pose2> f{options_.base};
  int j = 0;
  for (const ArmSegment& sg : arm_.segments)
    for (int m = 0; m < sg.modules(); ++m, ++j)
      f.push_back(f.back() * (j == module
                                  ? moving
                                  : sg.moduleTransform(m, states[static_cast<std::size_t>(j)])));
  std::vector<ArmLink> out = seg.type() == ArmSegment::Type::BinaryVgt
                                 ? build(states, f, module, &nodes, &q)
                                 : build(states, f, -1, nullptr, nullptr);
  if (framesOut) *framesOut = std::move(f);
  return out;
}

std::vector<ArmLink> ArmBody::build(const std::vector<int>& states, const std::vector<Pose2>& f,
                                    int moving, const VgtNodes* movingNodes,
                                    const std::array<double, 3>* movingLengths) const {
  std::vector<ArmLink> out;
  out.reserve(states.size() * 4 + 1);
  int j = 0;                   // global module index = level of its base frame
  int centre = centreNode(0);  // id of the current level's centre (zero-length links alias it)
  for (std::size_t si = 0; si < arm_.segments.size(); ++si) {
    const ArmSegment& seg = arm_.segments[si];
    const std::vector<int>& sh = shapes_[si];
    for (int m = 0; m < seg.modules(); ++m, ++j) {
      const Pose2& g = f[static_cast<std::size_t>(j)];
      const int state = states[static_cast<std::size_t>(j)];
      if (seg.type() == ArmSegment::Type::BinaryVgt) {
        const bool between = j == moving && movingNodes && movingLengths;
        const VgtNodes& n = between ? *movingNodes : nodes_[si][static_cast<std::size_t>(state)];
        // Actuator k's shape: its state's, or between l_min and l_max the l_min piece.
        auto actuator = [&](int k) {
          if (between)
            return sh[(*movingLengths)[static_cast<std::size_t>(k)] == seg.lMax() ? 1 : 0];
          return sh[(state >> k) & 1];
        };
        const Point2 bl = place(g, n.bl), br = place(g, n.br), tl = place(g, n.tl),
                     tr = place(g, n.tr);
        const int L0 = leftNode(j), R0 = rightNode(j), L1 = leftNode(j + 1), R1 = rightNode(j + 1);
        const int next = centreNode(j + 1);
        // The bottom crossbar is the previous module's top crossbar, unless this VGT segment
        // starts the arm, follows a revolute one or has another crossbar length.
        const ArmSegment* prev = si > 0 ? &arm_.segments[si - 1] : nullptr;
        if (m == 0 &&
            !(prev && prev->type() == ArmSegment::Type::BinaryVgt && prev->s() == seg.s()))
          out.push_back(makeLink(bl, br, sh[2], {L0, R0, centre}, j));
        // State bit k set: actuator q_{k+1} at l_max (arm.hpp).
        out.push_back(makeLink(bl, tl, actuator(0), {L0, L1, -1}, j));
        out.push_back(makeLink(br, tr, actuator(1), {R0, R1, -1}, j));
        out.push_back(makeLink(br, tl, actuator(2), {R0, L1, -1}, j));
        out.push_back(makeLink(tl, tr, sh[2], {L1, R1, next}, j));
        centre = next;
      } else {
        const Pose2& h = f[static_cast<std::size_t>(j) + 1];
        if (sh[static_cast<std::size_t>(m)] < 0)
          continue;  // zero length: the next level is this one
        const int next = centreNode(j + 1);
        out.push_back(makeLink({g.x, g.y}, {h.x, h.y}, sh[static_cast<std::size_t>(m)],
                               {centre, next, -1}, j));
        out.back().revolute = true;
        centre = next;
      }
    }
  }
  return out;
}

PolygonSet ArmBody::linkShape(double length) const {
  const double h = options_.linkWidth / 2;
  return {Polygon{{{0, -h}, {length, -h}, {length, h}, {0, h}}, {}}};
}

Polygon ArmBody::polygon(const ArmLink& link) const {
  return transformed(linkShape(lengths_[static_cast<std::size_t>(link.shape)]), link.pose).front();
}

bool ArmBody::adjacent(const ArmLink& a, const ArmLink& b) {
  for (int u : a.nodes)
    if (u >= 0 && std::find(b.nodes.begin(), b.nodes.end(), u) != b.nodes.end()) return true;
  return false;
}

bool linksIntersect(const ArmLink& a, const ArmLink& b, double width) {
  const double h = width / 2;
  auto corners = [h](const ArmLink& l, Point2* c, Point2& axis) {
    const double dx = l.b.x - l.a.x, dy = l.b.y - l.a.y;
    const double len = std::hypot(dx, dy);
    axis = len > 0 ? Point2{dx / len, dy / len} : Point2{1, 0};
    const double nx = -axis.y * h, ny = axis.x * h;
    c[0] = {l.a.x - nx, l.a.y - ny};
    c[1] = {l.b.x - nx, l.b.y - ny};
    c[2] = {l.b.x + nx, l.b.y + ny};
    c[3] = {l.a.x + nx, l.a.y + ny};
  };
  Point2 ca[4], cb[4], ua, ub;
  corners(a, ca, ua);
  corners(b, cb, ub);
  // Cull: each rectangle lies within (length + w) / 2 of its centre.
  const double ra = 0.5 * (std::hypot(a.b.x - a.a.x, a.b.y - a.a.y) + width);
  const double rb = 0.5 * (std::hypot(b.b.x - b.a.x, b.b.y - b.a.y) + width);
  const double cx = 0.5 * (a.a.x + a.b.x - b.a.x - b.b.x),
               cy = 0.5 * (a.a.y + a.b.y - b.a.y - b.b.y);
  if (cx * cx + cy * cy > (ra + rb) * (ra + rb)) return false;
  const Point2 axes[4] = {ua, {-ua.y, ua.x}, ub, {-ub.y, ub.x}};
  for (const Point2& ax : axes) {
    double minA = 1e300, maxA = -1e300, minB = 1e300, maxB = -1e300;
    for (int i = 0; i < 4; ++i) {
      const double pa = ca[i].x * ax.x + ca[i].y * ax.y, pb = cb[i].x * ax.x + cb[i].y * ax.y;
      minA = std::min(minA, pa);
      maxA = std::max(maxA, pa);
      minB = std::min(minB, pb);
      maxB = std::max(maxB, pb);
    }
    if (maxA < minB || maxB < minA) return false;  // a separating axis: closed sets apart
  }
  return true;
}

bool linksCollide(const ArmLink& a, const ArmLink& b, double width, double clearance) {
  if (!ArmBody::adjacent(a, b)) return linksIntersect(a, b, width);
  // Adjacent: only at a revolute joint, one link's node a shared by the other, is there a fold.
  auto sharesJointOf = [](const ArmLink& r, const ArmLink& o) {
    return r.revolute && std::find(o.nodes.begin(), o.nodes.end(), r.nodes[0]) != o.nodes.end();
  };
  const ArmLink* joint = sharesJointOf(a, b) ? &a : sharesJointOf(b, a) ? &b : nullptr;
  if (!joint) return false;  // truss geometry or a rigid mount
  ArmLink pa[2], pb[2];
  const int na = linkPartsAwayFromJoint(a, joint->a, clearance, pa),
            nb = linkPartsAwayFromJoint(b, joint->a, clearance, pb);
  for (int i = 0; i < na; ++i)
    for (int k = 0; k < nb; ++k)
      if (linksIntersect(pa[i], pb[k], width)) return true;
  return false;
}

}  // namespace dmg
