// Density-guided IK benchmark (include/dmg/arm/arm_ik.hpp) on the paper's two arms: the 12-module
// binary VGT as 6+6 and the 6-link revolute arm (K = 60) as 3+3. For random reachable goal
// frames (end frames of uniformly random configurations): median position and orientation
// error of the best (by position + orientationWeight·orientation error) of the first k
// samples, k = 1, 10, 100, from the density-guided sampler, from the beam search best(k), and
// from uniformly random configurations; time per sample and the tail build separately.
//
//   bench_arm_ik [--quick] [--explore] [--goals G]
//
// --quick (the ctest smoke test): 20 goals, k up to 10. --explore: the tail-grid and lookup
// variants (orientations, cell, trilinear / nearest, blur) on 300 goals, k = 1 and 10, the
// measurement behind IkOptions' defaults. Timings are wall-clock on a shared machine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/detail/parallel.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_ik.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"

#include "bench_support.hpp"

namespace {

using dmg::bench::fmtTime;
using dmg::bench::median;
using dmg::bench::secondsSince;

using dmg::Pose2;
using Clock = std::chrono::steady_clock;

std::vector<int> randomStates(const dmg::Arm& arm, std::mt19937_64& rng) {
  std::vector<int> s;
  for (const dmg::ArmSegment& seg : arm.segments)
    for (int m = 0; m < seg.modules(); ++m)
      s.push_back(static_cast<int>(rng() % static_cast<unsigned>(seg.statesPerModule())));
  return s;
}

struct Err {
  double pos = 0, ang = 0;
};

/// Errors of `frame` against `goal`.
Err errorOf(const Pose2& frame, const Pose2& goal) {
  return {std::hypot(frame.x - goal.x, frame.y - goal.y),
          std::abs(dmg::wrapAngle(frame.theta - goal.theta))};
}

/// Per k: the errors (over goals) of the best of the first k candidates.
struct BestOfK {
  std::vector<int> ks;
  std::vector<std::vector<Err>> perK;  // [k index][goal]
  explicit BestOfK(std::vector<int> k) : ks(std::move(k)), perK(ks.size()) {}
  void add(const std::vector<Err>& candidates, double w) {
    for (std::size_t i = 0; i < ks.size(); ++i) {
      Err best{1e300, 0};
      double bestCost = 1e300;
      for (int c = 0; c < ks[i] && c < static_cast<int>(candidates.size()); ++c) {
        const double cost = candidates[c].pos + w * candidates[c].ang;
        if (cost < bestCost) bestCost = cost, best = candidates[c];
      }
      perK[i].push_back(best);
    }
  }
  Err medianAt(std::size_t i) const {
    std::vector<double> p, a;
    for (const Err& e : perK[i]) p.push_back(e.pos), a.push_back(e.ang);
    return {median(p), median(a)};
  }
};

struct Case {
  const char* name;
  const char* file;
};

struct Result {
  BestOfK guided, beam, uniform;
  double tailSeconds = 0, firstSample = 0, guidedPerSample = 0, uniformPerSample = 0,
         beamSeconds = 0;
  double w = 0;
  int goals = 0;
  Result(const std::vector<int>& ks) : guided(ks), beam(ks), uniform(ks) {}
};

std::vector<Pose2> randomGoals(const dmg::Arm& arm, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Pose2> goals;
  for (int i = 0; i < n; ++i) goals.push_back(arm.forward(randomStates(arm, rng)));
  return goals;
}

Result run(const dmg::Arm& arm, const dmg::IkOptions& options, const std::vector<int>& ks,
           int nGoals, bool withBeam) {
  Result r(ks);
  r.goals = nGoals;
  const auto t0 = Clock::now();
  const dmg::DensityIkSampler ik(arm, options);
  r.tailSeconds = secondsSince(t0);
  r.w = ik.orientationWeight();
  const int kMax = ks.back();
  const std::vector<Pose2> goals = randomGoals(arm, nGoals, 2024);
  std::mt19937_64 rng(7), urng(8);
  double firstTime = 0, guidedTime = 0, uniformTime = 0, beamTime = 0;
  for (const Pose2& goal : goals) {
    std::vector<Err> g, u;
    // The first sample at a goal pays the base segment's pass of lookups; the sampler keeps
    // that segment's weights for the goal (per thread), so the others pay only the rest.
    auto t = Clock::now();
    g.push_back(errorOf(ik.sample(goal, rng).frame, goal));
    firstTime += secondsSince(t);
    t = Clock::now();
    for (int k = 1; k < kMax; ++k) g.push_back(errorOf(ik.sample(goal, rng).frame, goal));
    guidedTime += secondsSince(t);
    t = Clock::now();
    for (int k = 0; k < kMax; ++k) u.push_back(errorOf(arm.forward(randomStates(arm, urng)), goal));
    uniformTime += secondsSince(t);
    r.guided.add(g, r.w);
    r.uniform.add(u, r.w);
    if (withBeam) {
      // best(k) for each k: its own beam (the k best of each segment), not a prefix.
      for (std::size_t i = 0; i < ks.size(); ++i) {
        t = Clock::now();
        const std::vector<dmg::IkSample> b = ik.best(goal, ks[i]);
        beamTime += secondsSince(t);
        r.beam.perK[i].push_back(errorOf(b.front().frame, goal));
      }
    }
  }
  r.firstSample = firstTime / nGoals;
  r.guidedPerSample = kMax > 1 ? guidedTime / (double(nGoals) * (kMax - 1)) : 0;
  r.uniformPerSample = uniformTime / (double(nGoals) * kMax);
  r.beamSeconds = beamTime / nGoals;
  return r;
}

std::string src(const char* file) { return std::string(DMG_SOURCE_DIR) + "/" + file; }

void printMain(const Case& c, const dmg::Arm& arm, const Result& r, const Result& fine,
               const dmg::IkOptions& o) {
  const int n = o.orientations > 0 ? o.orientations : dmg::defaultOrientations(arm);
  std::printf("\n%s (%s), %d goals, orientation weight %.3f m/rad, tail grid N = %d\n", c.name,
              arm.describe().c_str(), r.goals, r.w, n);
  std::printf(
      "  tail build %s; per guided sample: first at a goal %s, further %s; per uniform sample %s;\n"
      "  beam search best(k) for all k above: %s per goal\n",
      fmtTime(r.tailSeconds).c_str(), fmtTime(r.firstSample).c_str(),
      fmtTime(r.guidedPerSample).c_str(), fmtTime(r.uniformPerSample).c_str(),
      fmtTime(r.beamSeconds).c_str());
  std::printf("  %-25s", "median error (pos m / ang rad)");
  for (int k : r.guided.ks) std::printf("   %16s", ("k = " + std::to_string(k)).c_str());
  std::printf("\n");
  auto row = [&](const char* name, const BestOfK& b) {
    std::printf("  %-33s", name);
    for (std::size_t i = 0; i < b.ks.size(); ++i) {
      const Err e = b.medianAt(i);
      std::printf("   %7.4f / %6.4f", e.pos, e.ang);
    }
    std::printf("\n");
  };
  row("density-guided, best of k", r.guided);
  row("beam search best(k), first", r.beam);
  row("uniform random, best of k", r.uniform);
  row("guided, tail cell R/248, nearest", fine.guided);
  std::printf("  (R/248 tails: build %s, first sample at a goal %s, further %s)\n",
              fmtTime(fine.tailSeconds).c_str(), fmtTime(fine.firstSample).c_str(),
              fmtTime(fine.guidedPerSample).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, explore = false;
  int goals = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--explore")) {
      explore = true;
    } else if (!std::strcmp(argv[i], "--goals") && i + 1 < argc) {
      goals = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--explore] [--goals G]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Case> cases{{"VGT 12 = 6+6", "maps/arms/vgt12.yaml"},
                                {"revolute 6 = 3+3, K = 60", "maps/arms/revolute6.yaml"}};
  dmg::IkOptions base;
  base.progress = false;
  std::printf("Density-guided IK: %u threads%s\n", dmg::detail::workerCount(),
              quick ? ", --quick" : "");

  if (explore) {
    if (goals == 0) goals = 300;
    std::printf(
        "\nTail-grid and lookup variants, %d goals: median position error (m) / orientation "
        "error (rad) of the best of k guided samples\n",
        goals);
    std::printf("%-26s %-5s %-8s %-10s %-6s %20s %20s %10s %10s\n", "arm", "N", "cell", "lookup",
                "blur", "k = 1", "k = 10", "tails", "1st sample");
    for (const Case& c : cases) {
      const dmg::Arm arm = dmg::loadArm(src(c.file));
      const double tailReach = arm.segments.back().reach();
      const std::vector<int> ns = arm.segments[0].type() == dmg::ArmSegment::Type::Revolute
                                      ? std::vector<int>{30, 120}
                                      : std::vector<int>{20, 40};
      struct Variant {
        int n;
        double cellDiv;
        dmg::IkLookup lookup;
        double blur;
      };
      const int n0 = dmg::defaultOrientations(arm);
      std::vector<Variant> variants;
      for (int n : ns)
        if (n != n0) variants.push_back({n, 62, dmg::IkLookup::Trilinear, 0});
      for (double div : {31.0, 62.0, 124.0, 248.0})
        for (dmg::IkLookup l : {dmg::IkLookup::Trilinear, dmg::IkLookup::Nearest})
          variants.push_back({n0, div, l, 0});
      for (double blur : {0.5, 1.0}) variants.push_back({n0, 62, dmg::IkLookup::Trilinear, blur});
      for (const Variant& v : variants) {
        dmg::IkOptions o = base;
        o.orientations = v.n;
        o.cell = tailReach / v.cellDiv;
        o.lookup = v.lookup;
        o.smoothing = v.blur;
        const Result r = run(arm, o, {1, 10}, goals, false);
        const Err e1 = r.guided.medianAt(0), e10 = r.guided.medianAt(1);
        char cell[32];
        std::snprintf(cell, sizeof cell, "R/%.0f", v.cellDiv);
        std::printf("%-26s %-5d %-8s %-10s %-6.1f %9.4f / %7.4f %9.4f / %7.4f %10s %10s\n", c.name,
                    v.n, cell, v.lookup == dmg::IkLookup::Trilinear ? "trilinear" : "nearest",
                    v.blur, e1.pos, e1.ang, e10.pos, e10.ang, fmtTime(r.tailSeconds).c_str(),
                    fmtTime(r.firstSample).c_str());
        std::fflush(stdout);
      }
    }
    return 0;
  }

  if (goals == 0) goals = quick ? 20 : 200;
  const std::vector<int> ks = quick ? std::vector<int>{1, 10} : std::vector<int>{1, 10, 100};
  const auto start = Clock::now();
  for (const Case& c : cases) {
    const dmg::Arm arm = dmg::loadArm(src(c.file));
    const Result r = run(arm, base, ks, goals, true);
    // The finer tail grid the --explore table favours, for comparison (not the default).
    dmg::IkOptions fineOptions = base;
    fineOptions.cell = arm.segments.back().reach() / 248;
    fineOptions.lookup = dmg::IkLookup::Nearest;
    const Result fine = run(arm, fineOptions, ks, goals, false);
    printMain(c, arm, r, fine, base);
    std::fflush(stdout);
  }
  std::printf("\nrun time %s\n", fmtTime(secondsSince(start)).c_str());
  return 0;
}
