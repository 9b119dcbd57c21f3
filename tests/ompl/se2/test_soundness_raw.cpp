// Soundness of the grid-first validity checker against a truth that shares no code with the
// library: this test reads the raw files itself (the .cfg, ROS map YAML + PGM, polygon world
// YAML, robot YAML) with its own small parsers and decides "the robot at (x, y, θ) touches the
// obstacles" with its own exact predicates, so a bug in the library's readers, its union, its
// rasterizer, its FCL wrapper or Boost.Geometry cannot hide behind an identical bug in the
// reference (tests/ompl/se2/test_grid_soundness.cpp compares with the library's own FCL check).
// The readers and the truth live in tests/support/raw_truth.hpp (shared with
// test_path_soundness_raw.cpp), which includes nothing from the library; its header comment
// states the truth's predicates for closed sets (touching counts).
//
// Orientation signs are computed in doubles: a state within ~1e-15 m of touching could be
// misjudged. No state is sampled on purpose at a touching pose: the smallest offset from a
// contact found by bisection is 1e-6 m, and uniform samples touch with probability zero.
//
// States per problem, θ uniform: uniform in the volume; near obstacle boundaries, half of them
// a point on a raw boundary edge offset by up to r_max + 2 cells and at least half within the
// finer grid's margin of a contact (bisection toward the edge, then a uniform offset); those
// near-contact states moved, per grid, to a cell corner and half-way between two orientations
// (the worst case of the margin argument); and a contact found by bisection along a random
// ray from a free state, offset by ±ε, ε log-uniform in [1e-6 m, the grid's margin]. Checked
// at side/400 × 72 (as test_grid_soundness.cpp) and at the planning default side/1024 × 144
// (planningGridOptions()): one grid per resolution, and on it a checker per band check
// (GridCheckerOptions::band: Exact, the default, and Fcl), both asked every state.
// Asserted: zero wrong answers of either checker in either direction, zero grid-Free states
// that collide, zero grid-Collision states that are free, zero states on which one of the
// band's exact checks alone differs from the truth (FclCollisionChecker, also all of
// FclValidityChecker; PlanarCollisionChecker, the exact 2-D check), and that each counted
// category is populated, so no zero is vacuous: the number of contacts found (ray and wedge
// tip), of near-contact and cell-corner states, of band states and of truly colliding ones,
// each against a lower bound argued where it is asserted, and that no free state within δ/2
// of touching (δ = kFreeSlack·h) is answered grid-Free.
//
// Thin wedges: cspace.hpp's margin argument holds for obstacle corners wider than
// α = 3.2e-6 rad (a pixel must see α·δ²/(8h²) > kTouchedCoverage of the corner). A world
// written by this test holds wedges of 0.5°, 0.05° and 4e-6 rad (covered: asserted), another
// wedges of 1e-7, 1e-9 and 1e-11 rad (below the documented resolution: counts printed only).
// Measured (10^6 states): none wrong up to 1e-7 rad; at 1e-9 rad ~1% of the tip states and at
// 1e-11 rad every colliding one are answered valid from a Free sample (the library's FCL
// agrees with the truth there: the grid's raster does not see the sliver).
//
// The twins of library code in raw_truth.hpp (INI/YAML/PGM reading, winding numbers, segment
// tests) are intended: the reference must not share code with what it checks.
//
// Environment: DMG_SOUNDNESS_STATES = uniform states per problem (default 150000); the other
// sets scale with it: half as many near-boundary states, n/50 ray contacts and n/150 contacts
// per wedge tip (two states each).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/bundled_problems.hpp"
#include "support/raw_truth.hpp"
#include "support/world_files.hpp"

namespace {

namespace ob = ompl::base;
using namespace dmg::test::raw;  // the truth, its readers, State and parallelFor

/// Two threads: CI runs tests on 2 cores.
constexpr unsigned kThreads = 2;

/// A contact found by bisection: the pose at distance t along `dir` from `from` is free for
/// t <= tFree and collides at tHit, tHit − tFree below 1e-12 m.
struct Contact {
  State from;
  double dx, dy, tFree, tHit;
  int tag;  ///< which wedge it aimed at (wedge worlds), −1 otherwise
};

bool inVolume(const Box& v, double x, double y) { return v.contains({x, y}); }

/// Marches from a free pose along (dx, dy) in steps of `step` until the truth collides, then
/// bisects. Contacts with features thinner than `step` may be skipped; that only picks which
/// contact is found.
bool findContact(const Truth& truth, const Box& vol, State from, double dx, double dy, double step,
                 double maxDistance, Truth::Scratch& scratch, Contact* out) {
  double lo = 0, hi = -1;
  for (double t = step; t <= maxDistance; t += step) {
    const double x = from.x + t * dx, y = from.y + t * dy;
    if (!inVolume(vol, x, y)) return false;
    if (truth.collides(x, y, from.theta, scratch)) {
      hi = t;
      break;
    }
    lo = t;
  }
  if (hi < 0) return false;
  // 1e-12 m: far below the smallest offset (1e-6 m) put on either side of the contact.
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (truth.collides(from.x + mid * dx, from.y + mid * dy, from.theta, scratch) ? hi : lo) = mid;
  }
  *out = {from, dx, dy, lo, hi, -1};
  return true;
}

std::vector<Contact> randomContacts(const Truth& truth, const Box& vol, double step, std::size_t n,
                                    std::uint64_t seed) {
  std::vector<Contact> out(n);
  std::vector<std::uint8_t> ok(n, 0);
  parallelFor(n, kThreads, [&](std::size_t i, Truth::Scratch& scratch) {
    std::mt19937_64 rng(seed + 7919 * i);
    std::uniform_real_distribution<double> ux(vol.minX, vol.maxX), uy(vol.minY, vol.maxY),
        ut(-kPi, kPi);
    const double diag = std::hypot(vol.maxX - vol.minX, vol.maxY - vol.minY);
    for (int attempt = 0; attempt < 1000 && !ok[i]; ++attempt) {
      const State s{ux(rng), uy(rng), ut(rng)};
      if (truth.collides(s.x, s.y, s.theta, scratch)) continue;
      const double phi = ut(rng);
      ok[i] =
          findContact(truth, vol, s, std::cos(phi), std::sin(phi), step, diag, scratch, &out[i]);
    }
  });
  std::vector<Contact> found;
  for (std::size_t i = 0; i < n; ++i)
    if (ok[i]) found.push_back(out[i]);
  return found;
}

/// ±ε about each contact, ε log-uniform in [1e-6 m, epsMax]: 1e-6 m keeps every state far
/// from touching (see the header); epsMax = the grid's margin, the band's half-width.
/// `offsets` gets each state's signed distance along its ray from the contact: −ε on the free
/// side (before tFree), +ε past tHit.
std::vector<State> aroundContacts(const std::vector<Contact>& contacts, double epsMax,
                                  std::mt19937_64& rng, std::vector<int>* tags,
                                  std::vector<double>* offsets) {
  std::uniform_real_distribution<double> ue(std::log(1e-6), std::log(std::max(epsMax, 2e-6)));
  std::vector<State> s;
  for (const Contact& c : contacts) {
    const double eOut = std::exp(ue(rng)), eIn = std::exp(ue(rng));
    s.push_back(
        {c.from.x + (c.tFree - eOut) * c.dx, c.from.y + (c.tFree - eOut) * c.dy, c.from.theta});
    s.push_back({c.from.x + (c.tHit + eIn) * c.dx, c.from.y + (c.tHit + eIn) * c.dy, c.from.theta});
    if (tags) tags->push_back(c.tag), tags->push_back(c.tag);
    offsets->push_back(-eOut), offsets->push_back(eIn);
  }
  return s;
}

/// The fraction of log-uniform ε in [1e-6, epsMax] that is at most x.
double logUniformBelow(double x, double epsMax) {
  epsMax = std::max(epsMax, 2e-6);
  return std::clamp(std::log(x / 1e-6) / std::log(epsMax / 1e-6), 0.0, 1.0);
}

/// A lower bound on a binomial count: n·p less 5 standard deviations (a false failure has
/// probability below 3e-7), never below 0.
std::size_t binomialLow(std::size_t n, double p) {
  const double mean = static_cast<double>(n) * p;
  return static_cast<std::size_t>(std::max(0.0, mean - 5 * std::sqrt(mean * (1 - p))));
}

/// A state moved to the worst case of the margin argument on `spec`: just inside a corner of
/// its cell (the cells are centred on the samples) and half-way between two orientations,
/// where the nearest sample is farthest (cspace.hpp: displacement ~ m).
State toCellCorner(const State& s, const dmg::GridSpec& spec, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> sign(0, 1);
  const double step = 2 * kPi / spec.orientations, eps = 1e-7;
  auto corner = [&](double v, double origin, double h) {
    return origin + (std::floor((v - origin) / h) + 0.5 + (sign(rng) ? eps : -eps)) * h;
  };
  return {corner(s.x, spec.originX, spec.cell), corner(s.y, spec.originY, spec.cell),
          corner(s.theta, 0.0, step)};
}

// ---- the check -------------------------------------------------------------------------

using dmg::test::envLong;

/// The two band checks of the grid checker, indexed as kBands.
constexpr dmg::BandCheck kBands[2] = {dmg::BandCheck::Exact, dmg::BandCheck::Fcl};

struct Tally {
  std::size_t states = 0, truthFree = 0, truthColliding = 0;
  std::size_t cls[4] = {0, 0, 0, 0};
  /// Wrong answers of the grid checker, per band check (kBands).
  std::size_t validButColliding[2] = {0, 0}, invalidButFree[2] = {0, 0};
  std::size_t gridFreeColliding = 0, gridCollisionFree = 0;
  std::size_t fclWrong = 0;     ///< the library's FCL check alone disagrees with the truth
  std::size_t planarWrong = 0;  ///< the library's exact 2-D check alone disagrees
  void add(const Tally& t) {
    states += t.states, truthFree += t.truthFree, truthColliding += t.truthColliding;
    for (int k = 0; k < 4; ++k) cls[k] += t.cls[k];
    for (int b = 0; b < 2; ++b)
      validButColliding[b] += t.validButColliding[b], invalidButFree[b] += t.invalidButFree[b];
    gridFreeColliding += t.gridFreeColliding, gridCollisionFree += t.gridCollisionFree;
    fclWrong += t.fclWrong, planarWrong += t.planarWrong;
  }
};

/// A wedge for the wedge worlds: tip, axis (unit, from the tip into the wedge), angle.
struct Wedge {
  Pt tip;
  double ax, ay, angle;
  std::string label;
};

struct Options {
  std::size_t nUniform, nNear, nContacts, nTipContacts;
  bool assertWedges = true;  ///< false: wedges sharper than the documented assumption
};

Options defaultOptions() {
  // 150000 uniform states per problem: the six problems' tests take 85 s together in a CI
  // run on 2 cores (measured; 13–22 s each, most of it the grid builds and the near-contact
  // and cell-corner sets), inside CI's ~90 s per test
  // even when another test shares the cores. More states cost little; the builds are fixed.
  const auto n = static_cast<std::size_t>(envLong("DMG_SOUNDNESS_STATES", 150000));
  return {n, n / 2, std::max<std::size_t>(n / 50, 100), std::max<std::size_t>(n / 150, 50)};
}

/// Runs the whole comparison for one problem, at both resolutions.
void checkProblem(const std::string& name, const std::string& cfg, const Options& opt,
                  const std::vector<Wedge>& wedges = {}) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  RawProblem raw = readRawProblem(cfg);
  if (!raw.skip.empty()) GTEST_SKIP() << raw.skip;
  const Truth& truth = *raw.truth;
  const dmg::Problem problem = dmg::loadProblem(cfg);
  const Box& vol = raw.volume;
  const double side = std::max(vol.maxX - vol.minX, vol.maxY - vol.minY);
  std::mt19937_64 rng(0x7a11 + std::hash<std::string>{}(name));

  // Resolution-independent states: uniform, near the raw boundary, contacts.
  std::vector<State> uniform(opt.nUniform);
  std::uniform_real_distribution<double> ux(vol.minX, vol.maxX), uy(vol.minY, vol.maxY),
      ut(-kPi, kPi), u01(0, 1);
  for (State& s : uniform) s = {ux(rng), uy(rng), ut(rng)};
  const double coarseCell = side / 400;
  // Near-boundary states: half of them a point on a raw boundary edge offset in a disc of
  // radius r_max + 2 cells (of the coarser grid: every pose whose robot can reach the edge's
  // neighbourhood where the band lies); the other half (at least) within a margin of a
  // contact: from a disc state that is free, bisection along the segment to the pose whose
  // reference point is the edge point (which touches when the robot holds its reference
  // point), then an offset uniform in [1e-6 m, m_fine] back out or further in, m_fine the
  // planning grid's worst-case displacement (cspace.hpp: h·√2/2 + 2·r_max·sin(π/2N)), the
  // smaller of the two grids' margins. Without the second half most of these states lie
  // deeper than a few margins, where the grid answers from its classes alone.
  const dmg::CspaceOptions planning = dmg::planningGridOptions();
  const double fineMargin = side / planning.cellsPerSide * std::sqrt(0.5) +
                            2 * truth.robotRadius() * std::sin(kPi / (2 * planning.orientations));
  std::vector<State> near;
  std::size_t nearContacts = 0;
  {
    const double reach = truth.robotRadius() + 2 * coarseCell;
    std::vector<double> lengths;
    for (const Segment& e : truth.edges())
      lengths.push_back(std::hypot(e.b.x - e.a.x, e.b.y - e.a.y));
    std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
    struct Candidate {
      State s;
      Pt edge;
    };
    std::vector<Candidate> disc;
    const std::size_t want = opt.nNear + 16 * (opt.nNear / 2);  // spare candidates for contacts
    for (std::size_t tries = 0; disc.size() < want && tries < 100 * want; ++tries) {
      const Segment& e = truth.edges()[pick(rng)];
      const double t = u01(rng), r = reach * std::sqrt(u01(rng)), phi = 2 * kPi * u01(rng);
      const Pt p{e.a.x + t * (e.b.x - e.a.x), e.a.y + t * (e.b.y - e.a.y)};
      const double x = p.x + r * std::cos(phi), y = p.y + r * std::sin(phi);
      if (inVolume(vol, x, y)) disc.push_back({{x, y, ut(rng)}, p});
    }
    const std::size_t nDisc = std::min(disc.size(), opt.nNear - opt.nNear / 2);
    for (std::size_t i = 0; i < nDisc; ++i) near.push_back(disc[i].s);
    // Contacts from the remaining candidates, in parallel, in batches of nNear/2 until
    // nNear/2 are found (15% of a batch in the wedge worlds, measured, where most disc states
    // within r_max of a wall collide; the batches stop as soon as enough are found).
    const std::uint64_t seed = rng();
    for (std::size_t first = nDisc; first < disc.size() && nearContacts < opt.nNear / 2;) {
      const std::size_t m = std::min(opt.nNear / 2, disc.size() - first);
      std::vector<State> found(m);
      std::vector<std::uint8_t> ok(m, 0);
      parallelFor(m, kThreads, [&](std::size_t k, Truth::Scratch& scratch) {
        const Candidate& c = disc[first + k];
        const double th = c.s.theta;
        if (truth.collides(c.s.x, c.s.y, th, scratch) ||
            !truth.collides(c.edge.x, c.edge.y, th, scratch))
          return;
        const double len = std::hypot(c.edge.x - c.s.x, c.edge.y - c.s.y);
        const double dx = (c.edge.x - c.s.x) / len, dy = (c.edge.y - c.s.y) / len;
        double lo = 0, hi = len;  // free at lo, colliding at hi
        // 1e-8 m: far below the smallest offset (1e-6 m) put on either side of the contact.
        while (hi - lo > 1e-8) {
          const double mid = 0.5 * (lo + hi);
          (truth.collides(c.s.x + mid * dx, c.s.y + mid * dy, th, scratch) ? hi : lo) = mid;
        }
        std::mt19937_64 r(seed + 6007 * (first + k));
        const double e =
            1e-6 + std::uniform_real_distribution<double>(0, 1)(r) * (fineMargin - 1e-6);
        const double t = r() % 2 ? lo - e : hi + e;
        if (!inVolume(vol, c.s.x + t * dx, c.s.y + t * dy)) return;
        found[k] = {c.s.x + t * dx, c.s.y + t * dy, th};
        ok[k] = 1;
      });
      for (std::size_t k = 0; k < m && nearContacts < opt.nNear / 2; ++k)
        if (ok[k]) near.push_back(found[k]), ++nearContacts;
      first += m;
    }
  }
  // The near-contact states are at least half of the near-boundary set. Why they are found:
  // there are 16 candidates per state wanted, a candidate succeeds when its disc state is free
  // (a fraction of the disc around an edge bounded below by the free side of the edge, minus
  // what walls within r_max take) and its edge pose touches, which it does whenever the robot
  // holds its reference point (every bundled robot and the wedge worlds' L do): 15% or more
  // of them succeed (measured), 2.4 times what is needed.
  EXPECT_GE(nearContacts, opt.nNear / 2) << name << ": too few near-contact states";
  EXPECT_GE(2 * nearContacts, near.size()) << name;
  // Step of the ray march: a quarter of the finer cell, finer than every bundled wall.
  const double step = side / 1024 / 4;
  std::vector<Contact> contacts = randomContacts(truth, vol, step, opt.nContacts, rng());
  // Wedge worlds: contacts aimed at each tip from within ±60° of its axis, starting r_max + 2
  // cells away, so that most first contacts are at the tip itself.
  std::vector<Contact> tipContacts;
  for (std::size_t w = 0; w < wedges.size(); ++w) {
    std::vector<Contact> found(opt.nTipContacts);
    std::vector<std::uint8_t> ok(found.size(), 0);
    const std::uint64_t seed = rng();
    parallelFor(found.size(), kThreads, [&](std::size_t i, Truth::Scratch& scratch) {
      std::mt19937_64 r(seed + 104729 * i);
      std::uniform_real_distribution<double> ua(-kPi / 3, kPi / 3), uth(-kPi, kPi);
      for (int attempt = 0; attempt < 100 && !ok[i]; ++attempt) {
        const double a = ua(r) + std::atan2(wedges[w].ay, wedges[w].ax);
        const double dx = std::cos(a), dy = std::sin(a);
        const double back = truth.robotRadius() + 2 * coarseCell;
        const State s{wedges[w].tip.x - back * dx, wedges[w].tip.y - back * dy, uth(r)};
        if (!inVolume(vol, s.x, s.y) || truth.collides(s.x, s.y, s.theta, scratch)) continue;
        ok[i] = findContact(truth, vol, s, dx, dy, step, 2 * back, scratch, &found[i]);
        found[i].tag = static_cast<int>(w);
      }
    });
    std::size_t perTip = 0;
    for (std::size_t i = 0; i < found.size(); ++i)
      if (ok[i]) tipContacts.push_back(found[i]), ++perTip;
    // Every seed should find its contact: its start is r_max + 2 cells before the tip, on the
    // side away from the wedge and the walls (free), and the ray passes over the tip, which
    // the robot, holding its reference point, then covers over a chord far longer than the
    // step. Half is asked, so that a change of robot or layout that loses a few still passes
    // and one that loses the wedge does not.
    EXPECT_GE(perTip, opt.nTipContacts / 2)
        << name << ": too few contacts at wedge " << wedges[w].label;
  }
  // Random rays from free states: a seed fails only if 1000 free starts in a row each send
  // their ray out of the volume before it meets an obstacle; with >= 5% of the uniform states
  // colliding (asserted below) that takes a per-attempt success rate below 7e-4, so at least
  // half of the seeds (in fact nearly all) find a contact.
  EXPECT_GE(contacts.size(), opt.nContacts / 2) << name << ": too few ray contacts";

  std::printf(
      "\n[%s] %zu polygons (library), %zu raw boundary edges, robot r_max %.3f; "
      "%zu uniform, %zu near-boundary states, %zu ray contacts, %zu tip contacts\n",
      name.c_str(), problem.world.obstacles.size(), truth.edges().size(), truth.robotRadius(),
      uniform.size(), near.size(), contacts.size(), tipContacts.size());

  struct Resolution {
    const char* label;
    int cellsPerSide, orientations;
  };
  for (const Resolution& res :
       {Resolution{"side/400 x 72", 400, 72},
        Resolution{"planning default", planning.cellsPerSide, planning.orientations}}) {
    dmg::CspaceOptions o;
    o.cell = side / res.cellsPerSide;
    o.orientations = res.orientations;
    o.storeOverlap = false;
    o.progress = false;
    o.threads = kThreads;
    auto grid = std::make_shared<const dmg::OverlapGrid>(
        dmg::buildOverlapGrid(problem.world, problem.robot, problem.bounds, o));
    const double margin = grid->info().margin;
    auto space = std::make_shared<ob::SE2StateSpace>();
    space->setBounds(dmg::realVectorBounds(problem.bounds));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    // One grid, a checker per band check; the first (Exact, the default) is si's.
    std::shared_ptr<dmg::GridValidityChecker> checkers[2];
    for (int b = 0; b < 2; ++b) {
      dmg::GridCheckerOptions co;
      co.band = kBands[b];
      checkers[b] =
          std::make_shared<dmg::GridValidityChecker>(si, grid, problem.world, problem.robot, co);
    }
    const dmg::GridValidityChecker& checker = *checkers[0];
    si->setStateValidityChecker(checkers[0]);
    si->setup();

    std::vector<int> tipTags;
    std::vector<double> bisectOffset, tipOffset;
    const std::vector<State> bisect = aroundContacts(contacts, margin, rng, nullptr, &bisectOffset);
    const std::vector<State> tips = aroundContacts(tipContacts, margin, rng, &tipTags, &tipOffset);
    // The worst case of the margin argument on this grid: the near-contact states (within
    // m_fine of a contact) moved to a corner of their cell, half-way between orientations.
    std::vector<State> corners;
    for (std::size_t i = near.size() - nearContacts; i < near.size(); ++i) {
      const State c = toCellCorner(near[i], grid->spec(), rng);
      if (inVolume(vol, c.x, c.y)) corners.push_back(c);
    }
    // Every near-contact state's cell corner is in the volume unless its cell straddles the
    // volume's edge; the maps' obstacles are mostly inside, so most are.
    EXPECT_GE(2 * corners.size(), nearContacts) << res.label << ": too few cell-corner states";
    const std::vector<std::pair<const char*, const std::vector<State>*>> sets{
        {"uniform", &uniform},
        {"near-boundary", &near},
        {"cell-corner", &corners},
        {"bisection", &bisect},
        {"wedge tips", &tips}};
    // δ = kFreeSlack·h, the dilation beyond the margin (cspace.hpp): a free state within δ/2 of
    // touching has, for every obstacle corner wider than ~1.3e-5 rad, a pixel touched by the
    // obstacle and by robot(s) ⊕ D at its nearest sample s (the free-class argument with the
    // disc B(q, δ − ε), ε <= δ/2), so it is never grid-Free.
    const double delta = grid->info().dilation - margin;
    std::printf("  %s: cell %.5f, N %d, margin %.5f\n", res.label, grid->spec().cell,
                grid->spec().orientations, margin);
    Tally total;
    std::vector<Tally> perWedge(wedges.size());
    std::size_t shown = 0;
    for (const auto& [label, states] : sets) {
      // Every set is populated (sizes asserted where it is built); the wedge tips exist only
      // in the wedge worlds.
      if (states == &tips && wedges.empty()) continue;
      EXPECT_FALSE(states->empty()) << res.label << ": set " << label << " is empty";
      if (states->empty()) continue;
      const std::size_t n = states->size();
      const std::vector<double>* offsets = states == &bisect ? &bisectOffset
                                           : states == &tips ? &tipOffset
                                                             : nullptr;
      std::vector<std::uint8_t> collides(n), validExact(n), validFcl(n), cls(n), fclCollides(n),
          planarCollides(n);
      std::vector<ob::ScopedState<ob::SE2StateSpace>> omplStates(
          kThreads, ob::ScopedState<ob::SE2StateSpace>(space));
      parallelFor(n, kThreads, [&](std::size_t i, Truth::Scratch& scratch) {
        const State& s = (*states)[i];
        collides[i] = truth.collides(s.x, s.y, s.theta, scratch);
        ob::ScopedState<ob::SE2StateSpace>& st = omplStates[scratch.thread];
        st->setXY(s.x, s.y);
        st->setYaw(s.theta);
        validExact[i] = si->isValid(st.get());
        validFcl[i] = checkers[1]->isValid(st.get());
        cls[i] = static_cast<std::uint8_t>(grid->classify(s.x, s.y, s.theta));
        // The band's two exact checks on their own, on every state: FCL (also all of
        // FclValidityChecker) and the exact 2-D check.
        fclCollides[i] = checker.fclChecker().inCollision(s.x, s.y, s.theta);
        planarCollides[i] = checker.planarChecker().inCollision(s.x, s.y, s.theta);
      });
      Tally t;
      // Free-side states within δ/2 of their contact, and those of them answered grid-Free.
      std::size_t closeFree = 0, closeFreeGridFree = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (offsets && (*offsets)[i] < 0 && -(*offsets)[i] <= delta / 2) {
          ++closeFree;
          closeFreeGridFree += cls[i] == static_cast<int>(dmg::CellClass::Free);
        }
        ++t.states;
        ++(collides[i] ? t.truthColliding : t.truthFree);
        ++t.cls[cls[i]];
        const std::uint8_t valid[2] = {validExact[i], validFcl[i]};
        bool wrong = false;
        for (int b = 0; b < 2; ++b) {
          const bool wrongValid = valid[b] && collides[i], wrongInvalid = !valid[b] && !collides[i];
          t.validButColliding[b] += wrongValid;
          t.invalidButFree[b] += wrongInvalid;
          wrong = wrong || wrongValid || wrongInvalid;
          if (states == &tips) {
            Tally& w = perWedge[tipTags[i]];
            w.validButColliding[b] += wrongValid, w.invalidButFree[b] += wrongInvalid;
          }
        }
        t.fclWrong += fclCollides[i] != collides[i];
        t.planarWrong += planarCollides[i] != collides[i];
        t.gridFreeColliding += cls[i] == static_cast<int>(dmg::CellClass::Free) && collides[i];
        t.gridCollisionFree +=
            cls[i] == static_cast<int>(dmg::CellClass::Collision) && !collides[i];
        if (states == &tips) {
          Tally& w = perWedge[tipTags[i]];
          ++w.states, ++(collides[i] ? w.truthColliding : w.truthFree), ++w.cls[cls[i]];
        }
        const bool wedgeExcused = !opt.assertWedges;
        if ((wrong || fclCollides[i] != collides[i] || planarCollides[i] != collides[i]) &&
            shown < 10) {
          ++shown;
          const State& s = (*states)[i];
          std::printf(
              "    %s %s state (%.17g, %.17g, %.17g): checker (exact band) %s, checker (FCL "
              "band) %s, raw truth %s, grid class %s, library FCL %s, library 2-D %s\n",
              wedgeExcused ? "[below the documented corner angle]" : "WRONG", label, s.x, s.y,
              s.theta, valid[0] ? "valid" : "invalid", valid[1] ? "valid" : "invalid",
              collides[i] ? "colliding" : "free",
              dmg::toString(static_cast<dmg::CellClass>(cls[i])),
              fclCollides[i] ? "collision" : "free", planarCollides[i] ? "collision" : "free");
        }
      }
      std::printf(
          "    %-13s %7zu states: truth free %7zu / colliding %7zu; grid free %6.2f%% "
          "band %6.2f%% collision %6.2f%%; valid-but-colliding %zu (FCL band %zu), "
          "invalid-but-free %zu (FCL band %zu), Free-colliding %zu, Collision-free %zu; "
          "library FCL wrong %zu, library 2-D wrong %zu\n",
          label, n, t.truthFree, t.truthColliding, 100.0 * t.cls[0] / n, 100.0 * t.cls[1] / n,
          100.0 * t.cls[2] / n, t.validButColliding[0], t.validButColliding[1], t.invalidButFree[0],
          t.invalidButFree[1], t.gridFreeColliding, t.gridCollisionFree, t.fclWrong, t.planarWrong);
      total.add(t);

      // Populated categories, so that the zeros below mean something: 5% of the states
      // free and 5% colliding, and (uniform) 5% of them answered from each grid class.
      if (states == &uniform) {
        EXPECT_GT(t.truthFree, n / 20) << res.label << ": too few free uniform states";
        EXPECT_GT(t.truthColliding, n / 20) << res.label << ": too few colliding states";
        EXPECT_GT(t.cls[0], n / 20) << res.label << ": too few grid-Free states";
        EXPECT_GT(t.cls[2], n / 20) << res.label << ": too few grid-Collision states";
      }
      if (offsets) {
        // Bisection and wedge-tip states: one free-side and one hit-side state per contact,
        // ε log-uniform in [1e-6, margin]. A fraction f = log((δ/2)/1e-6)/log(margin/1e-6)
        // of the free-side ones lie within δ/2 (about 0.7 here), so their count is at least
        // the binomial bound; none of them is grid-Free (argued above; not in the sharp-wedge
        // world, below the documented corner angle, where rays hit the wedges), so they are Band
        // (or a Collision class on a free state, which is counted as an error below): the band
        // holds at least as many.
        const std::size_t low = binomialLow(n / 2, logUniformBelow(delta / 2, margin));
        EXPECT_GE(closeFree, low) << res.label << " " << label;
        if (opt.assertWedges) {  // the sharp wedges are hit by random rays too
          EXPECT_EQ(closeFreeGridFree, 0u)
              << res.label << " " << label
              << ": free states within δ/2 of touching answered grid-Free";
          EXPECT_GE(t.cls[1], closeFree - closeFreeGridFree) << res.label << " " << label;
        }
        // The hit-side states are ε past a contact, colliding unless the ray crossed a
        // feature thinner than ε (<= the margin): the bundled walls and the wedges near
        // their tips (covered by the robot over a chord of centimetres) are not, so at least
        // half of the hit-side states collide; the free side is free unless the ray crossed
        // such a feature before its contact, so at least half of those are free.
        EXPECT_GE(t.truthColliding, n / 4) << res.label << " " << label;
        EXPECT_GE(t.truthFree, n / 4) << res.label << " " << label;
        std::printf(
            "    %-13s free states within delta/2 = %.2g m of touching: %zu (bound %zu), grid-Free "
            "%zu\n",
            label, delta / 2, closeFree, low, closeFreeGridFree);
      }
    }
    for (std::size_t w = 0; w < wedges.size(); ++w)
      std::printf(
          "    wedge %-12s %5zu tip states: truth free %5zu / colliding %5zu, band "
          "%5zu; valid-but-colliding %zu (FCL band %zu), invalid-but-free %zu (FCL band %zu)\n",
          wedges[w].label.c_str(), perWedge[w].states, perWedge[w].truthFree,
          perWedge[w].truthColliding, perWedge[w].cls[1], perWedge[w].validButColliding[0],
          perWedge[w].validButColliding[1], perWedge[w].invalidButFree[0],
          perWedge[w].invalidButFree[1]);
    std::fflush(stdout);
    if (opt.assertWedges) {
      for (int b = 0; b < 2; ++b) {
        EXPECT_EQ(total.validButColliding[b], 0u)
            << res.label << ", band " << dmg::toString(kBands[b])
            << ": valid for the checker, colliding for the raw truth";
        EXPECT_EQ(total.invalidButFree[b], 0u)
            << res.label << ", band " << dmg::toString(kBands[b])
            << ": invalid for the checker, free for the raw truth";
      }
      EXPECT_EQ(total.gridFreeColliding, 0u) << res.label << ": grid-Free states that collide";
      EXPECT_EQ(total.gridCollisionFree, 0u) << res.label << ": grid-Collision states, free";
      EXPECT_EQ(total.fclWrong, 0u) << res.label
                                    << ": the library's FCL check (FclCollisionChecker) "
                                       "disagrees with the raw truth";
      EXPECT_EQ(total.planarWrong, 0u)
          << res.label
          << ": the library's exact 2-D check (PlanarCollisionChecker) disagrees "
             "with the raw truth";
    }
  }
}

// ---- the bundled problems --------------------------------------------------------------
// Only maps/: the truth's parsers read ROS maps and polygon YAML, not OMPL.app's meshes.

std::vector<std::string> problemFiles() { return dmg::test::bundledProblems(); }
std::string testName(const std::string& path) { return dmg::test::problemTestName(path); }

TEST(RawSoundnessProblems, MapsHoldTheBundledProblems) {
  const std::vector<std::string> files = problemFiles();
  for (const char* p :
       {"ompl-mazes/normal.cfg", "ompl-mazes/thick.cfg", "worlds/maze.cfg", "worlds/bugtrap.cfg"})
    EXPECT_NE(std::find(files.begin(), files.end(), std::string(DMG_SOURCE_DIR) + "/maps/" + p),
              files.end())
        << p;
}

class RawSoundness : public ::testing::TestWithParam<std::string> {};

TEST_P(RawSoundness, CheckerAgreesWithRawTruth) {
  checkProblem(testName(GetParam()), GetParam(), defaultOptions());
}

INSTANTIATE_TEST_SUITE_P(Maps, RawSoundness, ::testing::ValuesIn(problemFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return testName(info.param);
                         });

// ---- the truth on hand-made cases ---------------------------------------------------------

/// Each clause of the truth decides at least one case here, so none of them is dead code.
RawRobot robotOf(Ring points) {
  RawRobot r{std::move(points), 0};
  for (const Pt& p : r.points) r.radius = std::max(r.radius, std::hypot(p.x, p.y));
  return r;
}

RawPolygon polygonOf(Ring outer, std::vector<Ring> holes = {}) {
  RawPolygon p{std::move(outer), std::move(holes), {}};
  for (const Pt& q : p.outer) p.box.add(q);
  return p;
}

TEST(RawSoundnessTruth, DecidesHandMadeCases) {
  // Binary fractions, so that the touching cases below are exact in doubles.
  const RawRobot tri = robotOf({{-0.125, -0.125}, {0.125, -0.125}, {0, 0.125}});
  // The hole clockwise: the non-zero rule does not care about orientation.
  const RawPolygon square = polygonOf({{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                                      {{{0.3, 0.3}, {0.3, 0.7}, {0.7, 0.7}, {0.7, 0.3}}});
  const Truth t({square}, nullptr, tri);
  Truth::Scratch s;
  EXPECT_TRUE(t.collides(0.15, 0.15, 0, s));   // wholly inside the material: vertex in obstacle
  EXPECT_FALSE(t.collides(0.5, 0.5, 0.3, s));  // wholly inside the hole
  EXPECT_FALSE(t.collides(2, 2, 1, s));        // far away
  EXPECT_TRUE(t.collides(0.5, 1.125, 0, s));   // base edge on the top edge: touching counts
  EXPECT_FALSE(t.collides(0.5, 1.125 + 1e-9, 0, s));
  // A 4 m bar across the square, its ends outside and no vertex of either inside the other:
  // only the edge–edge clause sees it.
  const Truth tbar({square}, nullptr, robotOf({{-2, -0.01}, {2, -0.01}, {2, 0.01}, {-2, 0.01}}));
  EXPECT_TRUE(tbar.collides(0.5, 0.15, 0, s));
  EXPECT_FALSE(tbar.collides(0.5, 1.5, 0, s));

  // A big robot around a small obstacle: only "an obstacle vertex lies in the robot" sees it.
  const Truth tb({polygonOf({{0, 0}, {0.01, 0}, {0, 0.01}})}, nullptr,
                 robotOf({{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}));
  EXPECT_TRUE(tb.collides(1, 1, 0.2, s));
  EXPECT_FALSE(tb.collides(20, 20, 0.2, s));

  // A 3 × 2 ROS map, 1 m pixels, origin (10, 20): only the top-left pixel (row 0, col 0) is
  // occupied, so the obstacle is [10, 11] × [21, 22] (row 0 is the top of the image).
  auto map = std::make_unique<RawMap>();
  map->width = 3, map->height = 2, map->resolution = 1, map->originX = 10, map->originY = 20;
  map->obstacle = std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0};
  const Truth tm({}, std::move(map), tri);
  EXPECT_TRUE(tm.collides(10.5, 21.5, 0, s));
  EXPECT_FALSE(tm.collides(10.5, 20.5, 0, s));
  EXPECT_TRUE(tm.collides(11.125, 21.5, 0, s));  // the left vertex on the pixel's side
  EXPECT_FALSE(tm.collides(11.125 + 1e-9, 21.5, 0, s));
}

// ---- thin wedges -----------------------------------------------------------------------

/// A 10 m × 10 m world: a frame of 0.5 m walls, a 2 m block, and one wedge per angle (3 m
/// long, tips pointing into open space), with a small L robot; written as the raw files.
std::vector<Wedge> writeWedgeWorld(const std::string& dir, const std::vector<double>& angles,
                                   const std::vector<std::string>& labels) {
  std::vector<Wedge> wedges;
  std::ostringstream w;
  w.precision(17);
  w << "polygons:\n"
    << "  - outer: [[0, 0], [10, 0], [10, 0.5], [0, 0.5]]\n"
    << "  - outer: [[0, 9.5], [10, 9.5], [10, 10], [0, 10]]\n"
    << "  - outer: [[0, 0], [0.5, 0], [0.5, 10], [0, 10]]\n"
    << "  - outer: [[9.5, 0], [10, 0], [10, 10], [9.5, 10]]\n"
    << "  - outer: [[6.5, 6.5], [8.5, 6.5], [8.5, 8.5], [6.5, 8.5]]\n";
  for (std::size_t k = 0; k < angles.size(); ++k) {
    // Wedge k: tip at (2 + 1.5 k, 2), axis pointing up-right, length 3 m.
    const double axis = kPi / 2 - 0.3 * static_cast<double>(k), len = 3;
    const Pt tip{2.0 + 1.5 * static_cast<double>(k), 2.0};
    const double half = angles[k] / 2;
    const Pt a{tip.x + len * std::cos(axis - half), tip.y + len * std::sin(axis - half)};
    const Pt b{tip.x + len * std::cos(axis + half), tip.y + len * std::sin(axis + half)};
    w << "  - outer: [[" << tip.x << ", " << tip.y << "], [" << a.x << ", " << a.y << "], [" << b.x
      << ", " << b.y << "]]\n";
    wedges.push_back({tip, std::cos(axis), std::sin(axis), angles[k], labels[k]});
  }
  dmg::test::writeFile(dir, "wedges.yaml", w.str());
  dmg::test::writeFile(dir, "robot.yaml",
                       "type: polygon\npoints: [[-0.3, -0.2], [0.3, -0.2], [0.3, 0.0], "
                       "[-0.1, 0.0], [-0.1, 0.2], [-0.3, 0.2]]\n");
  dmg::test::writeFile(dir, "wedges.cfg",
                       "[problem]\nrobot = robot.yaml\nworld = wedges.yaml\nstart.x = 1\n"
                       "start.y = 1\ngoal.x = 9\ngoal.y = 9\nvolume.min.x = 0\n"
                       "volume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n");
  return wedges;
}

TEST(RawSoundnessWedges, WedgesTheMarginArgumentCovers) {
  // 0.5°, 0.05° and 4e-6 rad: all wider than cspace.hpp's 3.2e-6 rad, so asserted.
  const std::string dir = dmg::test::scratchDir();
  const auto wedges = writeWedgeWorld(dir, {0.5 * kPi / 180, 0.05 * kPi / 180, 4e-6},
                                      {"0.5deg", "0.05deg", "4e-6rad"});
  checkProblem("wedges_covered", dir + "/wedges.cfg", defaultOptions(), wedges);
}

TEST(RawSoundnessWedges, WedgesSharperThanTheDocumentedAngle) {
  // 1e-7, 1e-9 and 1e-11 rad: below cspace.hpp's 3.2e-6 rad, where the margin argument makes
  // no promise; wrong answers are printed, not asserted.
  const std::string dir = dmg::test::scratchDir();
  const auto wedges = writeWedgeWorld(dir, {1e-7, 1e-9, 1e-11}, {"1e-7rad", "1e-9rad", "1e-11rad"});
  Options o = defaultOptions();
  o.assertWedges = false;
  checkProblem("wedges_sharp", dir + "/wedges.cfg", o, wedges);
}

}  // namespace
