// Every θ the readers take in is wrapped into OMPL's SE(2) range [−π, π) (wrapAngleSo2):
// property tests over θ + 2πk (k in −3..3) for fixed and random θ, for states files and for a
// problem file's start and goal. The same angle must come out for every k, inside the range,
// π must be accepted (as −π), and NaN / ±inf refused with a message naming the file, the line
// and the field.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"
#include "dmg/io/states_file.hpp"
#include "dmg/io/world.hpp"
#include "support/angles.hpp"
#include "support/world_files.hpp"

namespace {

using dmg::kPi;
using dmg::kTwoPi;

using dmg::test::circleGap;
using dmg::test::exact;
using dmg::test::tolerance;

/// The angles every property runs over: the boundaries, the values of the bug report, angles
/// near a boundary on either side, and random ones, small and large.
std::vector<double> baseAngles() {
  std::vector<double> t = {0.0,
                           kPi,
                           -kPi,
                           4.0,
                           kTwoPi,
                           -3.5,
                           std::nextafter(kPi, 0.0),
                           std::nextafter(-kPi, 0.0),
                           1e-300,
                           -1e-300,
                           3 * kPi / 2,
                           1e6 - 20.25};  // turned by up to ±3·2π, within the .cfg's ±1e6 rad
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> small(-10.0, 10.0), large(-1e5, 1e5);
  for (int i = 0; i < 24; ++i) t.push_back(small(rng));
  for (int i = 0; i < 6; ++i) t.push_back(large(rng));
  return t;
}

/// Each base angle θ and its θ + 2πk, k in −3..3, as doubles (what a user would write).
struct Turned {
  double base;
  std::vector<double> turns;  ///< index k + 3
};

std::vector<Turned> turnedAngles() {
  std::vector<Turned> out;
  for (double t : baseAngles()) {
    Turned a{t, {}};
    for (int k = -3; k <= 3; ++k) a.turns.push_back(t + kTwoPi * k);
    out.push_back(a);
  }
  return out;
}

/// What every wrapped angle must satisfy: in [−π, π), and the angle that was written.
void expectWrapped(double wrapped, double written) {
  EXPECT_GE(wrapped, -kPi) << exact(written);
  EXPECT_LT(wrapped, kPi) << exact(written);
  EXPECT_NEAR(circleGap(wrapped, written), 0.0, tolerance(written)) << exact(written);
}

TEST(StatesFileAngles, ThetaPlusTwoPiKReadsAsTheSameWrappedAngle) {
  const std::string dir = dmg::test::scratchDir();
  const std::vector<Turned> angles = turnedAngles();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::string csv = "x,y,theta\n# θ + 2πk for k = -3..3\n";
  std::vector<std::array<double, 3>> written;
  for (const Turned& a : angles)
    for (double t : a.turns) {
      const double x = u(rng), y = u(rng);
      written.push_back({x, y, t});
      csv += exact(x) + "," + exact(y) + "," + exact(t) + "\n";
    }
  const std::string path = dmg::test::writeFile(dir, "states.csv", csv);
  std::vector<std::array<double, 3>> read;
  dmg::forEachState(path, [&](double x, double y, double t) { read.push_back({x, y, t}); });
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i][0], written[i][0]);  // x and y as written, to the bit
    EXPECT_EQ(read[i][1], written[i][1]);
    expectWrapped(read[i][2], written[i][2]);
  }
  // The same angle for every k: the seven lines of one base angle agree with each other.
  for (std::size_t a = 0; a < angles.size(); ++a)
    for (int k = 0; k < 7; ++k)
      EXPECT_NEAR(circleGap(read[7 * a + k][2], read[7 * a + 3][2]), 0.0, tolerance(angles[a].base))
          << "theta " << exact(angles[a].base) << " k " << k - 3;
}

TEST(StatesFileAngles, PiIsAcceptedAsMinusPi) {
  const std::string dir = dmg::test::scratchDir();
  const std::string path = dmg::test::writeFile(
      dir, "pi.csv",
      "1,2," + exact(kPi) + "\n1,2," + exact(-kPi) + "\n1,2," + exact(3 * kPi) + "\n");
  std::vector<double> thetas;
  dmg::forEachState(path, [&](double, double, double t) { thetas.push_back(t); });
  ASSERT_EQ(thetas.size(), 3u);
  // OMPL's SO(2) holds −π and refuses +π: every one of the three must arrive as −π itself.
  for (double t : thetas) EXPECT_EQ(t, -kPi) << exact(t);
}

TEST(StatesFileAngles, NonFiniteValuesAreRefusedNamingTheField) {
  const std::string dir = dmg::test::scratchDir();
  const char* const names[] = {"x", "y", "theta"};
  for (const std::string bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "-1e999"})
    for (int field = 0; field < 3; ++field) {
      SCOPED_TRACE(bad + " as " + names[field]);
      std::string v[3] = {"1.5", "2.5", "0.5"};
      v[field] = bad;
      const std::string path = dmg::test::writeFile(
          dir, "bad.csv", "x,y,theta\n1,2,3\n" + v[0] + "," + v[1] + "," + v[2] + "\n");
      int calls = 0;
      dmg::test::expectErrorNaming(
          [&] { dmg::forEachState(path, [&](double, double, double) { ++calls; }); },
          {path, "line 3", std::string(names[field]) + " is not a finite number", bad});
      EXPECT_EQ(calls, 1);  // the good line before it was read, the bad one not
    }
  // What is not a number at all keeps its message.
  const std::string path = dmg::test::writeFile(dir, "text.csv", "1,2,north\n");
  dmg::test::expectErrorNaming([&] { dmg::forEachState(path, [](double, double, double) {}); },
                               {path, "line 1", "expected x,y,theta"});
}

// ---- problem files -------------------------------------------------------------------------

/// A problem in `dir` with the given start and goal thetas (as written), on a small world.
std::string writeProblem(const std::string& dir, const std::string& startTheta,
                         const std::string& goalTheta) {
  dmg::test::writeFile(
      dir, "world.yaml",
      "bounds: [0, 0, 10, 10]\npolygons:\n  - outer: [[4, 4], [6, 4], [6, 6], [4, 6]]\n");
  dmg::test::writeFile(
      dir, "robot.yaml",
      "type: polygon\npoints: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]\n");
  return dmg::test::writeFile(
      dir, "p.cfg",
      "[problem]\nrobot = robot.yaml\nworld = world.yaml\nstart.x = 1\nstart.y = 1\n"
      "start.theta = " +
          startTheta + "\ngoal.x = 9\ngoal.y = 9\ngoal.theta = " + goalTheta +
          "\nvolume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n");
}

TEST(ProblemFileAngles, StartAndGoalThetaPlusTwoPiKReadAsTheSameWrappedAngle) {
  const std::string dir = dmg::test::scratchDir();
  for (const Turned& a : turnedAngles()) {
    SCOPED_TRACE("theta " + exact(a.base));
    std::vector<double> starts, goals;
    for (std::size_t k = 0; k < a.turns.size(); ++k) {
      // The start turned by k, the goal by −k: both keys, in both directions.
      const double s = a.turns[k], g = a.turns[a.turns.size() - 1 - k];
      const dmg::Problem p = dmg::loadProblem(writeProblem(dir, exact(s), exact(g)));
      expectWrapped(p.start.theta, s);
      expectWrapped(p.goal.theta, g);
      EXPECT_EQ(p.start.x, 1.0);
      EXPECT_EQ(p.goal.y, 9.0);
      starts.push_back(p.start.theta);
      goals.push_back(p.goal.theta);
    }
    for (std::size_t k = 0; k < starts.size(); ++k) {
      EXPECT_NEAR(circleGap(starts[k], starts[3]), 0.0, tolerance(a.base));
      EXPECT_NEAR(circleGap(goals[k], goals[3]), 0.0, tolerance(a.base));
    }
  }
}

TEST(ProblemFileAngles, PiIsAcceptedAsMinusPi) {
  const std::string dir = dmg::test::scratchDir();
  // OMPL.app's own problems write π to 15 digits; OMPL's SO(2) holds [−π, π).
  for (const std::string& pi :
       std::vector<std::string>{exact(kPi), "3.14159265358979", exact(-kPi), exact(5 * kPi)}) {
    const dmg::Problem p = dmg::loadProblem(writeProblem(dir, pi, pi));
    expectWrapped(p.start.theta, std::stod(pi));
    expectWrapped(p.goal.theta, std::stod(pi));
  }
  const dmg::Problem p = dmg::loadProblem(writeProblem(dir, exact(kPi), exact(kPi)));
  EXPECT_EQ(p.start.theta, -kPi);
  EXPECT_EQ(p.goal.theta, -kPi);
}

TEST(ProblemFileAngles, NonFiniteThetasAreRefusedNamingTheKeyAndLine) {
  const std::string dir = dmg::test::scratchDir();
  for (const std::string bad : {"nan", "inf", "-inf", "1e999"}) {
    SCOPED_TRACE(bad);
    const std::string startBad = writeProblem(dir, bad, "0");
    dmg::test::expectErrorNaming([&] { dmg::loadProblem(startBad); },
                                 {startBad, "line 6", "start.theta", "finite number", bad});
    const std::string goalBad = writeProblem(dir, "0", bad);
    dmg::test::expectErrorNaming([&] { dmg::loadProblem(goalBad); },
                                 {goalBad, "line 9", "goal.theta", "finite number", bad});
    try {
      dmg::loadProblem(goalBad);
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).find("outside the volume"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
