// The arm validity checks of placed links (see the header).
#include "dmg/ompl/arm/arm_validity_checker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dmg {

// ---- the checker ---------------------------------------------------------------------------

namespace {
// Adjacent links only collide by folding over each other at their joint: say so.
std::string foldNote(const ArmLink& a, const ArmLink& b) {
  return ArmBody::adjacent(a, b) ? " (folded over each other at their joint)" : "";
}

}  // namespace

ArmLinkChecker::ArmLinkChecker(const Arm& arm, const PolygonSet& obstacles,
                               const ArmBodyOptions& options, const ArmCheckerOptions& checker)
    : body_(arm, options), obstacles_(obstacles), checker_(checker) {
  for (double L : body_.shapeLengths()) fcl_.emplace_back(obstacles_, body_.linkShape(L));
  if (!checker_.useGrid || obstacles_.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  const Box2 box = gridBounds();
  CspaceOptions o;
  o.cell =
      checker_.gridCell > 0 ? checker_.gridCell : (box.maxX - box.minX) / 256;  // why: the header
  o.orientations = checker_.gridOrientations;
  o.storeOverlap = false;  // only the classes are looked up
  o.threads = checker_.gridThreads;
  o.progress = false;
  const World world{obstacles_, {}, "arm validity checker obstacles"};
  for (double L : body_.shapeLengths()) {
    const Robot link{body_.linkShape(L), "link", "link of length " + std::to_string(L)};
    grids_.push_back(std::make_shared<const OverlapGrid>(buildOverlapGrid(world, link, box, o)));
  }
  grid_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Box2 ArmLinkChecker::gridBounds() const {
  const std::vector<double>& lengths = body_.shapeLengths();
  const double r = body_.arm().reach() +
                   (lengths.empty() ? 0.0 : *std::max_element(lengths.begin(), lengths.end()));
  const Pose2& b = body_.options().base;
  return {b.x - r, b.y - r, b.x + r, b.y + r};
}

const OverlapGrid* ArmLinkChecker::grid(int shape) const {
  return grids_.empty() ? nullptr : grids_.at(static_cast<std::size_t>(shape)).get();
}

void ArmLinkChecker::resetAnswerCounts() {
  grid_answers_.store(0, std::memory_order_relaxed);
  fcl_answers_.store(0, std::memory_order_relaxed);
}

bool ArmLinkChecker::linkHitsObstacles(int shape, const Pose2& pose) const {
  const auto k = static_cast<std::size_t>(shape);
  if (!grids_.empty()) {
    const CellClass c = grids_[k]->classify(pose.x, pose.y, pose.theta);
    if (c == CellClass::Free || c == CellClass::Collision) {
      grid_answers_.fetch_add(1, std::memory_order_relaxed);
      return c == CellClass::Collision;
    }
  }
  // Band, outside the grid's box, or no grid: the exact check.
  fcl_answers_.fetch_add(1, std::memory_order_relaxed);
  return fcl_[k].inCollision(pose);
}

bool ArmLinkChecker::obstacleCollision(const std::vector<ArmLink>& links, int* which) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (linkHitsObstacles(links[i].shape, links[i].pose)) {
      if (which) *which = static_cast<int>(i);
      return true;
    }
  return false;
}

bool ArmLinkChecker::selfCollision(const std::vector<ArmLink>& links, int* first,
                                   int* second) const {
  const double w = body_.options().linkWidth, c = body_.options().jointClearance;
  for (std::size_t i = 0; i < links.size(); ++i)
    for (std::size_t k = i + 1; k < links.size(); ++k) {
      if (linksCollide(links[i], links[k], w, c)) {
        if (first) *first = static_cast<int>(i);
        if (second) *second = static_cast<int>(k);
        return true;
      }
    }
  return false;
}

bool ArmLinkChecker::checkLinks(const std::vector<ArmLink>& links, int moving,
                                std::string* why) const {
  countCheck();
  return checkPlaced(links, moving, why);
}

bool ArmLinkChecker::linksValid(const std::vector<ArmLink>& links, std::string* why) const {
  return checkPlaced(links, -1, why);
}

bool ArmLinkChecker::checkPlaced(const std::vector<ArmLink>& links, int moving,
                                 std::string* why) const {
  const std::vector<double>& lengths = body_.shapeLengths();
  auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  for (std::size_t i = 0; i < links.size(); ++i) {
    const ArmLink& l = links[i];
    if (moving >= 0 && l.module < moving) continue;  // fixed during the step
    const double L = lengths[static_cast<std::size_t>(l.shape)];
    const double len = std::hypot(l.b.x - l.a.x, l.b.y - l.a.y);
    bool hit = false;
    if (std::fabs(len - L) <= 1e-9 * std::max(1.0, L)) {
      hit = linkHitsObstacles(l.shape, l.pose);
    } else {
      if (L > len) throw std::logic_error("checkLinks: a link is shorter than its shape");
      // n pieces [o_k, o_k + L] with o_k = k (len − L) / (n − 1): consecutive ones overlap
      // since (len − L) / (n − 1) <= L when n >= len / L, so their union is [0, len] exactly.
      const int n = static_cast<int>(std::ceil(len / L - 1e-12));
      const double c = std::cos(l.pose.theta), s = std::sin(l.pose.theta);
      for (int k = 0; k < n && !hit; ++k) {
        const double o = n > 1 ? k * (len - L) / (n - 1) : 0.0;
        hit = linkHitsObstacles(l.shape, Pose2{l.pose.x + o * c, l.pose.y + o * s, l.pose.theta});
      }
    }
    if (hit)
      return fail("link " + std::to_string(i) + " (module " + std::to_string(l.module) +
                  ") hits an obstacle");
  }
  if (body_.options().selfCollision) {
    const double w = body_.options().linkWidth, c = body_.options().jointClearance;
    for (std::size_t i = 0; i < links.size(); ++i)
      for (std::size_t k = i + 1; k < links.size(); ++k) {
        const int mi = links[i].module, mk = links[k].module;
        // Two fixed or two rigidly carried links: as at the step's ends (the header, also for
        // the links at the turning joint, which are never both).
        if (moving >= 0 && ((mi < moving && mk < moving) || (mi > moving && mk > moving))) continue;
        if (!linksCollide(links[i], links[k], w, c)) continue;
        return fail("links " + std::to_string(i) + " and " + std::to_string(k) + " (modules " +
                    std::to_string(mi) + ", " + std::to_string(mk) + ") collide" +
                    foldNote(links[i], links[k]));
      }
  }
  if (why) why->clear();
  return true;
}

}  // namespace dmg
