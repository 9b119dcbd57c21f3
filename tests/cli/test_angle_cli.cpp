// End to end: every θ the commands read is one angle modulo 2π. `dmg check` (both checkers),
// `dmg query`, `dmg plan`, `dmg ik` and `dmg plan-arm` are run on θ + 2πk (k in −3..3) for
// fixed and random θ; each must give the same answer for every k, echo the wrapped angle in
// [−π, π) and x, y exactly as written (17 significant digits), accept π, refuse NaN and ±inf
// naming the field, and `dmg plan` must refuse a bad start or goal before it builds a grid.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"
#include "support/angles.hpp"
#include "support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using dmg::kPi;
using dmg::kTwoPi;
using dmg::test::CliRun;
using dmg::test::quoted;
using dmg::test::runDmg;

const std::string kMaps = std::string(DMG_SOURCE_DIR) + "/maps/";
const std::string kMaze = kMaps + "worlds/maze.cfg";

using dmg::test::circleGap;
using dmg::test::exact;
using dmg::test::tolerance;

/// A number printed by dmg, read back whole (the field must be nothing but the number).
double number(const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  EXPECT_TRUE(!field.empty() && *end == '\0') << "not a number: '" << field << "'";
  return v;
}

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, by);) out.push_back(item);
  if (!s.empty() && s.back() == by) out.emplace_back();
  return out;
}

/// The lines of an output that ends each with '\n'.
std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out = split(s, '\n');
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

void expectWrapped(double printed, double written) {
  EXPECT_GE(printed, -kPi) << exact(written);
  EXPECT_LT(printed, kPi) << exact(written);
  EXPECT_NEAR(circleGap(printed, written), 0.0, tolerance(written)) << exact(written);
}

/// One state and its θ + 2πk, k = −3..3 (index k + 3).
struct Group {
  double x, y, theta;
  std::array<double, 7> turns;
};

/// The maze's start (free, and the car is symmetric under a half turn, so free at π too) at
/// the angles of the bug report, then random states over the maze and near its walls.
std::vector<Group> stateGroups() {
  std::vector<std::array<double, 3>> s;
  for (double t : {kPi, -kPi, 0.0, 4.0, kTwoPi, -3.5, std::nextafter(kPi, 0.0)})
    s.push_back({2.0, 2.0, t});
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> u(0.3, 19.7), wall(3.2, 4.8), t(-10.0, 10.0);
  for (int i = 0; i < 60; ++i) s.push_back({u(rng), u(rng), t(rng)});
  for (int i = 0; i < 60; ++i) s.push_back({u(rng), wall(rng), t(rng)});  // the wall at y = 4
  std::vector<Group> out;
  for (const auto& v : s) {
    Group g{v[0], v[1], v[2], {}};
    for (int k = -3; k <= 3; ++k) g.turns[k + 3] = v[2] + kTwoPi * k;
    out.push_back(g);
  }
  return out;
}

std::string statesCsv(const std::vector<Group>& groups) {
  std::string csv = "x,y,theta\n";
  for (const Group& g : groups)
    for (double t : g.turns) csv += exact(g.x) + "," + exact(g.y) + "," + exact(t) + "\n";
  return csv;
}

std::string writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The output lines of check or query, one per written state, with x and y checked to be
/// echoed exactly and θ wrapped; returns the fields after θ.
std::vector<std::vector<std::string>> echoedRows(const CliRun& r, const std::vector<Group>& groups,
                                                 const std::string& header, std::size_t extra) {
  std::vector<std::vector<std::string>> rows;
  const std::vector<std::string> out = lines(r.out);
  EXPECT_EQ(out.size(), 7 * groups.size() + 1) << r.err;
  if (out.size() != 7 * groups.size() + 1) return rows;
  EXPECT_EQ(out[0], header);
  for (std::size_t i = 0; i < 7 * groups.size(); ++i) {
    const Group& g = groups[i / 7];
    const std::vector<std::string> f = split(out[i + 1], ',');
    EXPECT_EQ(f.size(), 3 + extra) << out[i + 1];
    if (f.size() != 3 + extra) return {};
    EXPECT_EQ(number(f[0]), g.x) << out[i + 1];  // to the bit
    EXPECT_EQ(number(f[1]), g.y) << out[i + 1];
    expectWrapped(number(f[2]), g.turns[i % 7]);
    rows.emplace_back(f.begin() + 2, f.end());
  }
  return rows;
}

TEST(AngleCli, CheckGivesOneAnswerForThetaPlusTwoPiKWithEitherChecker) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  const std::vector<Group> groups = stateGroups();
  const std::string states = writeText(dir + "states.csv", statesCsv(groups));
  std::map<std::string, std::vector<std::string>> verdicts;  // checker → per line
  for (const std::string checker : {"fcl", "grid"}) {
    SCOPED_TRACE(checker);
    const CliRun r = runDmg(
        dir, "check --checker " + checker + " --problem " + quoted(kMaze) + " --states " +
                 quoted(states) + " --cell 0.1 --orientations 36 --grid " + quoted(dir + "g.dmgc"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = echoedRows(r, groups, "x,y,theta,valid,source", 2);
    ASSERT_EQ(rows.size(), 7 * groups.size());
    std::set<std::string> seen;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string& v = rows[i][1];
      ASSERT_TRUE(v == "true" || v == "false") << v;
      verdicts[checker].push_back(v);
      seen.insert(v);
      // One answer per state: every k agrees with k = 0.
      EXPECT_EQ(v, rows[i - i % 7 + 3][1]) << "state " << i / 7 << " k " << int(i % 7) - 3
                                           << " theta " << exact(groups[i / 7].turns[i % 7]);
    }
    EXPECT_EQ(seen.size(), 2u) << "the states should include valid and invalid ones";
    // The free start at θ = π, 4, 2π, −3.5, ... is valid (OMPL keeps +π as −π).
    for (std::size_t i = 0; i < 7 * 7; ++i)
      EXPECT_EQ(rows[i][1], "true") << "start at theta " << exact(groups[i / 7].turns[i % 7]);
  }
  // Both checkers are exact: they agree line by line.
  EXPECT_EQ(verdicts["grid"], verdicts["fcl"]);
}

TEST(AngleCli, QueryGivesOneClassForThetaPlusTwoPiK) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  const std::string grid = dir + "g.dmgc";
  ASSERT_EQ(runDmg(dir, "cspace --problem " + quoted(kMaze) + " --cell 0.25 --orientations 16 -o " +
                            quoted(grid))
                .code,
            0);
  const std::vector<Group> groups = stateGroups();
  const std::string states = writeText(dir + "states.csv", statesCsv(groups));
  const CliRun r = runDmg(dir, "query " + quoted(grid) + " --states " + quoted(states));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = echoedRows(r, groups, "x,y,theta,overlap,class", 2);
  ASSERT_EQ(rows.size(), 7 * groups.size());
  std::set<std::string> classes;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& k0 = rows[i - i % 7 + 3];
    classes.insert(rows[i][2]);
    EXPECT_EQ(rows[i][2], k0[2]) << "state " << i / 7 << " k " << int(i % 7) - 3;
    // The wrapped θ of two k differ in the last bits only: the interpolated overlap with them.
    EXPECT_NEAR(number(rows[i][1]), number(k0[1]), 1e-9)
        << "state " << i / 7 << " k " << int(i % 7) - 3;
  }
  EXPECT_GE(classes.size(), 2u);
}

TEST(AngleCli, CheckAndQueryRefuseNonFiniteValuesNamingTheField) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  const std::string grid = dir + "g.dmgc";
  ASSERT_EQ(runDmg(dir, "cspace --problem " + quoted(kMaze) + " --cell 0.5 --orientations 8 -o " +
                            quoted(grid))
                .code,
            0);
  const char* const names[] = {"x", "y", "theta"};
  for (const std::string bad : {"nan", "inf", "-inf", "1e999"})
    for (int field = 0; field < 3; ++field) {
      std::string v[3] = {"2", "2", "0"};
      v[field] = bad;
      const std::string states =
          writeText(dir + "bad.csv", "2,2,0\n" + v[0] + "," + v[1] + "," + v[2] + "\n");
      const std::string needle = std::string(names[field]) + " is not a finite number";
      for (const std::string& cmd :
           {"check --checker fcl --problem " + quoted(kMaze) + " --states " + quoted(states),
            "query " + quoted(grid) + " --states " + quoted(states)}) {
        SCOPED_TRACE(cmd + " with " + bad + " as " + names[field]);
        const CliRun r = runDmg(dir, cmd);
        EXPECT_EQ(r.code, 1);
        for (const std::string& n : {states, std::string("line 2"), needle})
          EXPECT_NE(r.err.find(n), std::string::npos) << "stderr lacks '" << n << "': " << r.err;
      }
    }
}

// ---- dmg plan ----------------------------------------------------------------------------------

/// maze.cfg with the goal moved to x = 2.123456789012345 (six digits would not echo it) and
/// its theta written as given.
std::string mazeWithGoal(const std::string& dir, const std::string& goalTheta,
                         const std::string& goalY = "18.0") {
  std::ifstream in(kMaze);
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.rfind("goal.theta", 0) == 0) line = "goal.theta = " + goalTheta;
    if (line.rfind("goal.x", 0) == 0) line = "goal.x = 2.123456789012345";
    if (line.rfind("goal.y", 0) == 0) line = "goal.y = " + goalY;
    if (line.rfind("robot", 0) == 0) line = "robot = " + kMaps + "robots/car.yaml";
    if (line.rfind("world", 0) == 0) line = "world = " + kMaps + "worlds/maze.yaml";
    text += line + "\n";
  }
  return writeText(dir + "maze.cfg", text);
}

TEST(AngleCli, PlanReachesAGoalAtThetaPlusTwoPiK) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> t(-kPi, kPi);
  // π itself (OMPL.app's own paths end there), the values of the bug report, a random one.
  for (const double base : {kPi, 4.0, -3.5, t(rng)})
    for (int k = -3; k <= 3; ++k) {
      const double goal = base + kTwoPi * k;
      SCOPED_TRACE("goal theta " + exact(goal));
      // The grid checker on a coarse grid for two k (its build is cached), FCL for the rest.
      const std::string checker =
          k == 0 || k == 3 ? "grid --cell 0.1 --orientations 36 --grid " + quoted(dir + "g.dmgc")
                           : std::string("fcl");
      const CliRun r = runDmg(dir, "plan --problem " + quoted(mazeWithGoal(dir, exact(goal))) +
                                       " --checker " + checker + " --runtime 20");
      ASSERT_EQ(r.code, 0) << r.err << r.out;
      const std::vector<std::string> out = lines(r.out);
      ASSERT_FALSE(out.empty());
      const std::vector<std::string> last = split(out.back(), ' ');
      ASSERT_EQ(last.size(), 3u) << out.back();
      // The path ends at the goal as read: x to the bit, θ wrapped.
      EXPECT_EQ(number(last[0]), 2.123456789012345);
      EXPECT_EQ(number(last[1]), 18.0);
      expectWrapped(number(last[2]), goal);
    }
}

TEST(AngleCli, PlanRefusesABadStartOrGoalBeforeBuildingTheGrid) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  const std::string grid = dir + "g.dmgc";
  // The goal inside the wall at y = 4 (the car at any θ overlaps it), and a NaN goal θ.
  struct Case {
    std::string cfg;
    std::vector<std::string> named;
  };
  const std::vector<Case> cases = {
      {mazeWithGoal(dir, exact(kPi), "4.0"), {"the goal", "collides"}},
  };
  for (const Case& c : cases) {
    const CliRun r = runDmg(dir, "plan --problem " + quoted(c.cfg) + " --grid " + quoted(grid));
    EXPECT_EQ(r.code, 1) << r.out;
    for (const std::string& n : c.named) EXPECT_NE(r.err.find(n), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(grid)) << "the grid was built before the goal was checked";
    const CliRun b = runDmg(
        dir, "bench --problem " + quoted(c.cfg) + " --runs 1 --out " + quoted(dir + "bench"));
    EXPECT_EQ(b.code, 1) << b.out;
    for (const std::string& n : c.named) EXPECT_NE(b.err.find(n), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir + "bench")) << "bench started work before the goal was checked";
  }
  for (const std::string bad : {"nan", "inf", "-inf"}) {
    const std::string cfg = mazeWithGoal(dir, bad);
    const CliRun r = runDmg(dir, "plan --problem " + quoted(cfg) + " --grid " + quoted(grid));
    EXPECT_EQ(r.code, 1);
    for (const std::string& n : {cfg, std::string("goal.theta"), std::string("finite number")})
      EXPECT_NE(r.err.find(n), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("outside the volume"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(grid));
  }
}

// ---- the arm commands --------------------------------------------------------------------------

const std::string kArms = kMaps + "arms/";

TEST(AngleCli, IkGivesOneAnswerForAGoalAtThetaPlusTwoPiK) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  const std::string arm = dir + "vgt6.yaml";
  writeText(
      arm,
      "name: vgt6\ntype: binary_vgt\nmodules: 6\nl_min: 0.12\nl_max: 0.2\ns: 0.2\nsplit: [3, 3]\n");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> t(-kPi, kPi);
  for (const double base : {kPi, -1.2, t(rng)}) {
    nlohmann::json first;
    for (int k = -3; k <= 3; ++k) {
      const double goal = base + kTwoPi * k;
      SCOPED_TRACE("goal theta " + exact(goal));
      const CliRun r =
          runDmg(dir, "ik --arm " + quoted(arm) + " --goal=0.5,0.9," + exact(goal) +
                          " --samples 20 --top 3 --json --cache " + quoted(dir + "tails.dmgt"));
      ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      expectWrapped(j["goal"][2].get<double>(), goal);
      EXPECT_EQ(j["goal"][0].get<double>(), 0.5);
      ASSERT_FALSE(j["results"].empty());
      if (k == -3) {
        first = j;
        continue;
      }
      EXPECT_EQ(j["reachable"], first["reachable"]);
      ASSERT_EQ(j["results"].size(), first["results"].size());
      for (std::size_t i = 0; i < j["results"].size(); ++i) {
        EXPECT_EQ(j["results"][i]["states"], first["results"][i]["states"]) << "result " << i;
        EXPECT_NEAR(j["results"][i]["orientation_error"].get<double>(),
                    first["results"][i]["orientation_error"].get<double>(), 1e-12);
      }
    }
  }
}

TEST(AngleCli, PlanArmTakesRevoluteStopsModuloKAndGoalsModuloTwoPi) {
  const std::string dir = dmg::test::testDir("dmg_angle_");
  auto planArm = [&](const std::string& start, const std::string& goal) {
    return runDmg(dir, "plan-arm --arm " + quoted(kArms + "revolute6.yaml") + " --map " +
                           quoted(kArms + "obstacles.yaml") + " --start " + start + " --goal=" +
                           goal + " --runtime 0.5 --json --tails " + quoted(dir + "tails.dmgt"));
  };
  // Stop s of a 60-stop joint is the angle 2πs/60: s + 60m is the same joint angle.
  const std::vector<int> stops = {15, 0, 0, 0, 0, 0};
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> turns(-3, 3);
  const double goalTheta = -0.8;
  for (int trial = 0; trial < 4; ++trial) {
    std::string start;
    for (std::size_t j = 0; j < stops.size(); ++j)
      start += (j ? "," : "") + std::to_string(stops[j] + 60 * (trial == 0 ? 0 : turns(rng)));
    const double goal = goalTheta + kTwoPi * (trial - 1);
    SCOPED_TRACE("--start " + start + " --goal theta " + exact(goal));
    const CliRun r = planArm(start, "1.0,-1.3," + exact(goal));
    ASSERT_TRUE(r.code == 0 || r.code == 2) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_FALSE(j["path"].empty());
    EXPECT_EQ(j["path"][0].get<std::vector<int>>(), stops);  // the start, its stops in [0, 60)
    expectWrapped(j["goal"][2].get<double>(), goal);
  }
  // A binary VGT module's states are no angle: out of range stays an error.
  const CliRun vgt = runDmg(dir, "plan-arm --arm " + quoted(kArms + "vgt12.yaml") + " --map " +
                                     quoted(kArms + "obstacles.yaml") +
                                     " --start 8,0,0,0,0,0,0,0,0,0,0,0 --goal=1,0,0 " +
                                     "--runtime 0.5 --tails " + quoted(dir + "vgt.dmgt"));
  EXPECT_EQ(vgt.code, 1) << vgt.out;
  // No wrap saves a NaN or an infinite goal: the field is named.
  for (const std::string bad : {"nan", "inf", "-inf"}) {
    const CliRun r = planArm("15,0,0,0,0,0", "1.0,-1.3," + bad);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("theta is not a finite number"), std::string::npos) << r.err;
  }
}

}  // namespace
