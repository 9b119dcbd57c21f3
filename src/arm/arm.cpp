#include "dmg/arm/arm.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dmg/core/grid.hpp"

namespace dmg {

// ---- VGT geometry --------------------------------------------------------------------------

namespace {

using Vec = std::array<double, 2>;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// The longest length an arm may have, in metres (every link, actuator and crossbar). Far
/// beyond any arm; what it guards is the arithmetic: 10^5 links of 1e6 m reach 1e11 m, whose
/// default workspace cell (reach / 62) squared is still finite, while lengths near 1e300 make
/// the cell volume overflow and every density silently 0 (mass NaN).
constexpr double kMaxArmLength = 1e6;
const std::string kLengthRange = "(0, 1e6] metres";

/// Intersects the circles (p0, r0) and (p1, r1); returns the point to the left of the
/// directed line p0 → p1 when `left`, else the one to the right. False when the circles do
/// not meet in two distinct points.
bool intersectCircles(const Vec& p0, double r0, const Vec& p1, double r1, bool left, Vec& out) {
  const double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
  const double d = std::hypot(dx, dy);
  if (!(d > 0)) return false;
  const double a = (r0 * r0 - r1 * r1 + d * d) / (2 * d);
  const double h2 = r0 * r0 - a * a;
  if (!(h2 > 0)) return false;
  const double h = std::sqrt(h2);
  const double ux = dx / d, uy = dy / d;  // along p0 → p1
  const double nx = -uy, ny = ux;         // left normal
  const double sign = left ? 1.0 : -1.0;
  out = {p0[0] + a * ux + sign * h * nx, p0[1] + a * uy + sign * h * ny};
  return true;
}

/// Solves one module; throws std::invalid_argument describing the impossible geometry.
VgtNodes solveVgt(double q1, double q2, double q3, double s, int state) {
  VgtNodes n;
  n.bl = {0.0, s / 2};
  n.br = {0.0, -s / 2};
  // state < 0: lengths between the states (ArmSegment::vgtNodesAt).
  const std::string which =
      (state >= 0 ? "binary_vgt: fields 'l_min', 'l_max', 's': in state " + std::to_string(state)
                  : std::string("binary_vgt: at intermediate actuator lengths")) +
      " (q1 = " + num(q1) + ", q2 = " + num(q2) + ", q3 = " + num(q3) + ", s = " + num(s) + ") ";
  // T_L: circles (B_R, q3) and (B_L, q1); from B_R to B_L the x > 0 side is on the right.
  if (!intersectCircles(n.br, q3, n.bl, q1, /*left=*/false, n.tl))
    throw std::invalid_argument(which +
                                "the circles (B_L, q1) and (B_R, q3) do not intersect; expected "
                                "|q1 - q3| < s < q1 + q3");
  // T_R: circles (B_R, q2) and (T_L, s), on the other side of B_R → T_L from B_L. B_L is on
  // the left of that directed line (T_L has x > 0), so T_R is on the right.
  if (!intersectCircles(n.br, q2, n.tl, s, /*left=*/false, n.tr))
    throw std::invalid_argument(which +
                                "the circles (T_L, s) and (B_R, q2) do not intersect; expected "
                                "|s - q2| < q3 < s + q2");
  return n;
}

Pose2 vgtEndFrame(const VgtNodes& n) {
  const double ox = 0.5 * (n.tl[0] + n.tr[0]), oy = 0.5 * (n.tl[1] + n.tr[1]);
  const double yx = n.tl[0] - n.tr[0], yy = n.tl[1] - n.tr[1];  // y axis: T_R → T_L
  // x axis = y axis turned by −90°: (yy, −yx); θ = atan2(−yx, yy).
  return {ox, oy, std::atan2(-yx, yy)};
}

/// cos and sin of 2πk/K, exact at multiples of a quarter turn.
void stopCosSin(int k, int K, double& c, double& s) {
  const long long q4 = 4LL * k;
  if (q4 % K == 0) {
    static const double cs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    const int q = static_cast<int>((q4 / K) % 4);
    c = cs[q][0];
    s = cs[q][1];
    return;
  }
  const double phi = kTwoPi * k / K;
  c = std::cos(phi);
  s = std::sin(phi);
}

}  // namespace

// ---- ArmSegment ----------------------------------------------------------------------------

ArmSegment ArmSegment::binaryVgt(int modules, double lMin, double lMax, double s) {
  auto fail = [](const std::string& field, const std::string& expected) {
    throw std::invalid_argument("binary_vgt: field '" + field + "': expected " + expected);
  };
  if (modules < 1) fail("modules", "at least 1 module, got " + std::to_string(modules));
  auto checkLength = [&](const std::string& field, double v) {
    if (!(v > 0 && v <= kMaxArmLength))
      fail(field, "a length in " + kLengthRange + ", got " + num(v));
  };
  checkLength("l_min", lMin);
  checkLength("l_max", lMax);
  checkLength("s", s);
  if (!(lMin < lMax))
    fail("l_min", "l_min < l_max, got l_min = " + num(lMin) + ", l_max = " + num(lMax));
  ArmSegment seg;
  seg.type_ = Type::BinaryVgt;
  seg.modules_ = modules;
  seg.states_ = 8;
  seg.lMin_ = lMin;
  seg.lMax_ = lMax;
  seg.s_ = s;
  seg.buildTables();
  return seg;
}

ArmSegment ArmSegment::revolute(std::vector<double> links, int stops) {
  auto fail = [](const std::string& field, const std::string& expected) {
    throw std::invalid_argument("revolute: field '" + field + "': expected " + expected);
  };
  if (stops < 1 || stops > (1 << 20))
    fail("stops", "an integer K in [1, 2^20], got " + std::to_string(stops));
  if (links.empty()) fail("links", "at least one link length");
  for (std::size_t i = 0; i < links.size(); ++i)
    if (!(links[i] >= 0 && links[i] <= kMaxArmLength))
      fail("links[" + std::to_string(i) + "]", "a length in [0, 1e6] metres, got " + num(links[i]));
  if (links.size() > 100000) fail("links", "at most 100000 links");
  ArmSegment seg;
  seg.type_ = Type::Revolute;
  seg.modules_ = static_cast<int>(links.size());
  seg.states_ = stops;
  seg.links_ = std::move(links);
  seg.buildTables();
  return seg;
}

void ArmSegment::buildTables() {
  table_.assign(static_cast<std::size_t>(modules_) * states_, Pose2{});
  if (type_ == Type::BinaryVgt) {
    std::array<Pose2, 8> one;
    for (int st = 0; st < 8; ++st) {
      const double q1 = (st & 1) ? lMax_ : lMin_;
      const double q2 = (st & 2) ? lMax_ : lMin_;
      const double q3 = (st & 4) ? lMax_ : lMin_;
      one[st] = vgtEndFrame(solveVgt(q1, q2, q3, s_, st));
    }
    for (int m = 0; m < modules_; ++m)
      std::copy(one.begin(), one.end(), table_.begin() + static_cast<std::ptrdiff_t>(m) * 8);
  } else {
    for (int m = 0; m < modules_; ++m) {
      const double L = links_[m];
      for (int k = 0; k < states_; ++k) {
        double c, s;
        stopCosSin(k, states_, c, s);
        table_[static_cast<std::size_t>(m) * states_ + k] = {L * c, L * s, kTwoPi * k / states_};
      }
    }
  }
}

const char* ArmSegment::typeName() const {
  return type_ == Type::BinaryVgt ? "binary_vgt" : "revolute";
}

long double ArmSegment::configurationCount() const {
  long double n = 1;
  for (int i = 0; i < modules_; ++i) n *= states_;
  return n;
}

bool ArmSegment::bruteForceFeasible() const {
  return configurationCount() <= static_cast<long double>(kMaxBruteForceConfigurations);
}

const Pose2& ArmSegment::moduleTransform(int module, int state) const {
  if (module < 0 || module >= modules_)
    throw std::out_of_range("arm segment: module " + std::to_string(module) + " not in [0, " +
                            std::to_string(modules_) + ")");
  if (state < 0 || state >= states_)
    throw std::out_of_range("arm segment: state " + std::to_string(state) + " not in [0, " +
                            std::to_string(states_) + ")");
  return table_[static_cast<std::size_t>(module) * states_ + state];
}

void ArmSegment::checkStates(const std::vector<int>& states) const {
  if (states.size() != static_cast<std::size_t>(modules_))
    throw std::invalid_argument("arm segment: expected " + std::to_string(modules_) +
                                " states (one per module), got " + std::to_string(states.size()));
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i] < 0 || states[i] >= states_)
      throw std::invalid_argument("arm segment: state of module " + std::to_string(i) +
                                  " must be in [0, " + std::to_string(states_) + "), got " +
                                  std::to_string(states[i]));
}

Pose2 ArmSegment::forward(const std::vector<int>& states) const {
  checkStates(states);
  Pose2 g;
  for (int m = 0; m < modules_; ++m)
    g = g * table_[static_cast<std::size_t>(m) * states_ + states[m]];
  return g;
}

std::vector<Pose2> ArmSegment::frames(const std::vector<int>& states) const {
  checkStates(states);
  std::vector<Pose2> out;
  out.reserve(modules_ + 1);
  out.push_back(Pose2{});
  for (int m = 0; m < modules_; ++m)
    out.push_back(out.back() * table_[static_cast<std::size_t>(m) * states_ + states[m]]);
  return out;
}

VgtNodes ArmSegment::vgtNodes(int state) const {
  if (type_ != Type::BinaryVgt) throw std::logic_error("vgtNodes: not a binary_vgt segment");
  if (state < 0 || state >= 8)
    throw std::out_of_range("vgtNodes: state " + std::to_string(state) + " not in [0, 8)");
  return solveVgt((state & 1) ? lMax_ : lMin_, (state & 2) ? lMax_ : lMin_,
                  (state & 4) ? lMax_ : lMin_, s_, state);
}

VgtNodes ArmSegment::vgtNodesAt(double q1, double q2, double q3) const {
  if (type_ != Type::BinaryVgt) throw std::logic_error("vgtNodesAt: not a binary_vgt segment");
  if (!(std::isfinite(q1) && std::isfinite(q2) && std::isfinite(q3)))
    throw std::invalid_argument("vgtNodesAt: actuator lengths must be finite");
  return solveVgt(q1, q2, q3, s_, -1);
}

Pose2 ArmSegment::vgtTransformAt(double q1, double q2, double q3) const {
  // The same two calls buildTables() makes, so the lattice lengths give the table's frames.
  return vgtEndFrame(vgtNodesAt(q1, q2, q3));
}

std::array<double, 3> ArmSegment::vgtLengths(int state) const {
  if (type_ != Type::BinaryVgt) throw std::logic_error("vgtLengths: not a binary_vgt segment");
  if (state < 0 || state >= 8)
    throw std::out_of_range("vgtLengths: state " + std::to_string(state) + " not in [0, 8)");
  return {(state & 1) ? lMax_ : lMin_, (state & 2) ? lMax_ : lMin_, (state & 4) ? lMax_ : lMin_};
}

Pose2 ArmSegment::revoluteTransformAt(int module, double phi) const {
  if (type_ != Type::Revolute)
    throw std::logic_error("revoluteTransformAt: not a revolute segment");
  if (module < 0 || module >= modules_)
    throw std::out_of_range("revoluteTransformAt: module " + std::to_string(module) +
                            " not in [0, " + std::to_string(modules_) + ")");
  const double L = links_[static_cast<std::size_t>(module)];
  return {L * std::cos(phi), L * std::sin(phi), phi};
}

std::vector<int> ArmSegment::configuration(std::uint64_t index) const {
  std::vector<int> st(modules_);
  for (int m = modules_ - 1; m >= 0; --m) {
    st[m] = static_cast<int>(index % static_cast<std::uint64_t>(states_));
    index /= static_cast<std::uint64_t>(states_);
  }
  if (index != 0) throw std::out_of_range("arm segment: configuration index beyond K^m");
  return st;
}

double ArmSegment::reach() const {
  double r = 0;
  for (int m = 0; m < modules_; ++m) {
    double best = 0;
    for (int k = 0; k < states_; ++k) {
      const Pose2& t = table_[static_cast<std::size_t>(m) * states_ + k];
      best = std::max(best, std::hypot(t.x, t.y));
    }
    r += best;
  }
  return r;
}

std::string ArmSegment::describe() const {
  std::ostringstream o;
  o << typeName() << ", " << modules_ << (type_ == Type::BinaryVgt ? " modules" : " links");
  if (type_ == Type::BinaryVgt) {
    o << ", l_min " << lMin_ << ", l_max " << lMax_ << ", s " << s_;
  } else {
    o << ", " << states_ << " stops, links [";
    for (std::size_t i = 0; i < links_.size(); ++i) o << (i ? ", " : "") << links_[i];
    o << "]";
  }
  o << ", " << static_cast<double>(configurationCount()) << " configurations";
  return o.str();
}

// ---- Arm -----------------------------------------------------------------------------------

int Arm::modules() const {
  int n = 0;
  for (const auto& s : segments) n += s.modules();
  return n;
}

long double Arm::configurationCount() const {
  long double n = 1;
  for (const auto& s : segments) n *= s.configurationCount();
  return n;
}

double Arm::reach() const {
  double r = 0;
  for (const auto& s : segments) r += s.reach();
  return r;
}

Pose2 Arm::forward(const std::vector<int>& states) const {
  if (states.size() != static_cast<std::size_t>(modules()))
    throw std::invalid_argument("arm: expected " + std::to_string(modules()) +
                                " states (one per module), got " + std::to_string(states.size()));
  Pose2 g;
  std::size_t at = 0;
  for (const auto& seg : segments) {
    std::vector<int> part(states.begin() + at, states.begin() + at + seg.modules());
    g = g * seg.forward(part);
    at += seg.modules();
  }
  return g;
}

std::vector<Pose2> Arm::frames(const std::vector<int>& states) const {
  if (states.size() != static_cast<std::size_t>(modules()))
    throw std::invalid_argument("arm: expected " + std::to_string(modules()) +
                                " states (one per module), got " + std::to_string(states.size()));
  std::vector<Pose2> out{Pose2{}};
  std::size_t at = 0;
  for (const auto& seg : segments) {
    std::vector<int> part(states.begin() + at, states.begin() + at + seg.modules());
    const Pose2 base = out.back();
    const auto fs = seg.frames(part);
    for (std::size_t i = 1; i < fs.size(); ++i) out.push_back(base * fs[i]);
    at += seg.modules();
  }
  return out;
}

std::string Arm::describe() const {
  std::ostringstream o;
  o << (name.empty() ? "arm" : name) << ": " << segments.size() << " segment"
    << (segments.size() == 1 ? "" : "s") << ", " << modules() << " modules, "
    << static_cast<double>(configurationCount()) << " configurations";
  for (std::size_t i = 0; i < segments.size(); ++i)
    o << "\n  [" << i << "] " << segments[i].describe();
  return o.str();
}

}  // namespace dmg
