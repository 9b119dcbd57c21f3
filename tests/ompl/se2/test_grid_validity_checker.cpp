// The grid-first validity checker: refusing a grid of another map or robot, the grid
// cache (stale and corrupted files rebuilt, never trusted), bounds, counters, clearance; bad
// planning inputs through loadProblem and the `dmg plan` / `dmg check` command line; `dmg
// check` agreeing with FCL line by line; `dmg plan --json` solving the bug trap.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "core/detail/output_file.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/cli_run.hpp"
#include "support/random_polygons.hpp"
#include "support/world_files.hpp"

namespace {

namespace fs = std::filesystem;
namespace ob = ompl::base;
using dmg::test::kTestPi;

const dmg::Box2 kBounds{0, 0, 10, 10};

dmg::World worldA() {
  dmg::PolygonSet o = dmg::test::boxSet(4, 4, 6, 6);
  o.push_back(dmg::test::boxSet(1, 7, 2, 9)[0]);
  return {dmg::normalize(o), kBounds, "worldA.yaml"};
}
dmg::World worldB() {  // A with one block moved by 0.5 m
  dmg::PolygonSet o = dmg::test::boxSet(4.5, 4, 6.5, 6);
  o.push_back(dmg::test::boxSet(1, 7, 2, 9)[0]);
  return {dmg::normalize(o), kBounds, "worldB.yaml"};
}
dmg::Robot robotL() { return {dmg::test::lRobot(), "lshape", "lshape.yaml"}; }
dmg::Robot robotComb() { return {dmg::test::combRobot(), "comb", "comb.yaml"}; }

dmg::CspaceOptions smallOptions() {
  dmg::CspaceOptions o;
  o.cell = 0.05;
  o.orientations = 36;
  o.storeOverlap = false;
  o.progress = false;
  o.threads = 2;
  return o;
}

ob::SpaceInformationPtr makeSi(const dmg::Box2& b) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(b));
  return std::make_shared<ob::SpaceInformation>(space);
}

/// Expects `f` to throw E with a message containing every one of `parts`; returns the message.
template <class E, class F>
std::string expectThrowNaming(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an exception naming " << ::testing::PrintToString(parts);
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "': " << msg;
    return msg;
  }
  return {};
}

bool sameClasses(const dmg::OverlapGrid& a, const dmg::OverlapGrid& b) {
  return a.spec() == b.spec() && a.classBytes() == b.classBytes() &&
         std::memcmp(a.classData(), b.classData(), a.classBytes()) == 0;
}

/// One grid for A and the L robot, built once for the suite.
const std::shared_ptr<const dmg::OverlapGrid>& gridA() {
  static const auto g = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(worldA(), robotL(), kBounds, smallOptions()));
  return g;
}

// ---- refusing grids of other inputs -------------------------------------------------------

TEST(GridValidityChecker, RefusesAGridBuiltForAnotherMapOrRobot) {
  auto si = makeSi(kBounds);
  EXPECT_NO_THROW(dmg::GridValidityChecker(si, gridA(), worldA(), robotL()));
  expectThrowNaming<std::invalid_argument>(
      [&] { dmg::GridValidityChecker(si, gridA(), worldB(), robotL()); },
      {"another map", "worldB.yaml"});
  expectThrowNaming<std::invalid_argument>(
      [&] { dmg::GridValidityChecker(si, gridA(), worldA(), robotComb()); },
      {"another robot", "comb.yaml"});
  // The same geometry under another name is the same map: the digest is of the geometry.
  dmg::World renamed = worldA();
  renamed.source = "copy-of-A.yaml";
  EXPECT_NO_THROW(dmg::GridValidityChecker(si, gridA(), renamed, robotL()));
  // A change of one vertex by 1e-9 is another map.
  dmg::World nudged = worldA();
  nudged.obstacles[0].outer[0].x += 1e-9;
  EXPECT_THROW(dmg::GridValidityChecker(si, gridA(), nudged, robotL()), std::invalid_argument);
  EXPECT_THROW(dmg::GridValidityChecker(si, nullptr, worldA(), robotL()), std::invalid_argument);
}

TEST(GridValidityChecker, LoadOrBuildRebuildsAStaleCache) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string path = dir + "grid.dmgc";
  bool rebuilt = false;
  std::string reason;
  auto a =
      dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
  EXPECT_TRUE(rebuilt);
  EXPECT_NE(reason.find("no cached grid"), std::string::npos) << reason;
  ASSERT_TRUE(fs::exists(path));
  EXPECT_TRUE(sameClasses(*a, *gridA()));
  // Same inputs: loaded.
  auto a2 =
      dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
  EXPECT_FALSE(rebuilt);
  EXPECT_EQ(reason, "cached");
  EXPECT_TRUE(sameClasses(*a2, *a));

  // World B at A's path: rebuilt for B, and says why.
  auto b =
      dmg::loadOrBuildGrid(path, worldB(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
  EXPECT_TRUE(rebuilt);
  EXPECT_NE(reason.find("another map"), std::string::npos) << reason;
  EXPECT_NE(reason.find(path), std::string::npos) << reason;
  EXPECT_EQ(b->info().worldDigest, dmg::geometryDigest(worldB().obstacles));
  EXPECT_FALSE(sameClasses(*b, *a));
  auto si = makeSi(kBounds);
  EXPECT_NO_THROW(dmg::GridValidityChecker(si, b, worldB(), robotL()));
  EXPECT_THROW(dmg::GridValidityChecker(si, b, worldA(), robotL()), std::invalid_argument);
  // The grids already handed out for A are untouched by the rewrite of the file (memory maps).
  EXPECT_TRUE(sameClasses(*a2, *gridA()));
  EXPECT_NO_THROW(dmg::GridValidityChecker(si, a2, worldA(), robotL()));
  // The file now holds B's grid: B loads it.
  dmg::loadOrBuildGrid(path, worldB(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
  EXPECT_FALSE(rebuilt) << reason;

  // Another robot: rebuilt.
  auto c =
      dmg::loadOrBuildGrid(path, worldB(), robotComb(), kBounds, smallOptions(), &rebuilt, &reason);
  EXPECT_TRUE(rebuilt);
  EXPECT_NE(reason.find("another robot"), std::string::npos) << reason;
  EXPECT_EQ(c->info().robotDigest, dmg::geometryDigest(robotComb().shape));

  // Other options (cell, orientations): rebuilt, naming both grids.
  dmg::CspaceOptions o = smallOptions();
  o.orientations = 24;
  auto d = dmg::loadOrBuildGrid(path, worldB(), robotComb(), kBounds, o, &rebuilt, &reason);
  EXPECT_TRUE(rebuilt);
  EXPECT_NE(reason.find("wanted"), std::string::npos) << reason;
  EXPECT_EQ(d->spec().orientations, 24);
}

// A path the user chose (plan/check --grid) may hold their only copy of another map's grid:
// it is refused, never replaced, unless forced; a grid of the same inputs at another cell or
// N that covers the bounds is used as it is.
TEST(GridValidityChecker, AUsersGridIsNeverReplacedWithoutForce) {
  const std::string dir = dmg::test::testDir("dmg_gvc_user_");
  const std::string path = dir + "mine.dmgc";
  const auto refuse = dmg::StaleGrid::Refuse;
  bool rebuilt = false;
  std::string reason;
  dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason,
                       refuse);
  EXPECT_TRUE(rebuilt) << "an absent file is built";
  const auto bytesOf = [&] {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string mine = bytesOf();

  // Another map, another robot, a grid not covering the bounds: refused, file unchanged.
  expectThrowNaming<std::runtime_error>(
      [&] {
        dmg::loadOrBuildGrid(path, worldB(), robotL(), kBounds, smallOptions(), &rebuilt, &reason,
                             refuse);
      },
      {path, "another map", "--force", "worldB.yaml"});
  expectThrowNaming<std::runtime_error>(
      [&] {
        dmg::loadOrBuildGrid(path, worldA(), robotComb(), kBounds, smallOptions(), &rebuilt,
                             &reason, refuse);
      },
      {path, "another robot", "--force"});
  const dmg::Box2 wider{0, 0, 12, 10};
  expectThrowNaming<std::runtime_error>(
      [&] {
        dmg::loadOrBuildGrid(path, worldA(), robotL(), wider, smallOptions(), &rebuilt, &reason,
                             refuse);
      },
      {path, "does not cover the volume"});
  EXPECT_EQ(bytesOf(), mine);

  // The same inputs with other options: the user's grid is used, and the reason says so.
  dmg::CspaceOptions o = smallOptions();
  o.orientations = 24;
  auto used = dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, o, &rebuilt, &reason, refuse);
  EXPECT_FALSE(rebuilt) << reason;
  EXPECT_NE(reason.find("the options ask"), std::string::npos) << reason;
  EXPECT_EQ(used->spec(), gridA()->spec());
  EXPECT_TRUE(sameClasses(*used, *gridA()));
  EXPECT_EQ(bytesOf(), mine);

  // --force: rebuilt for what was asked.
  dmg::detail::setOutputForce(true);
  auto b = dmg::loadOrBuildGrid(path, worldB(), robotL(), kBounds, smallOptions(), &rebuilt,
                                &reason, refuse);
  dmg::detail::setOutputForce(false);
  EXPECT_TRUE(rebuilt);
  EXPECT_EQ(b->info().worldDigest, dmg::geometryDigest(worldB().obstacles));
  EXPECT_NE(bytesOf(), mine);
}

TEST(GridValidityChecker, ACorruptedCacheIsRebuiltNotTrusted) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string path = dir + "grid.dmgc";
  dmg::saveOverlapGrid(path, *gridA());
  const std::uintmax_t size = fs::file_size(path);
  ASSERT_GT(size, 4096u + 16u);
  // A byte in the class section (just after the 4096-byte aligned header area), then one in
  // the header, then a truncated file.
  for (const std::uintmax_t at :
       {std::uintmax_t{4096 + (size - 4096) / 2}, std::uintmax_t{40}, std::uintmax_t{0}}) {
    SCOPED_TRACE("corruption at byte " + std::to_string(at));
    dmg::saveOverlapGrid(path, *gridA());
    if (at == 0) {
      fs::resize_file(path, size - 100);
    } else {
      std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(static_cast<std::streamoff>(at));
      char byte = 0;
      f.read(&byte, 1);
      byte = static_cast<char>(byte ^ 0x10);
      f.seekp(static_cast<std::streamoff>(at));
      f.write(&byte, 1);
    }
    EXPECT_THROW(dmg::loadOverlapGrid(path), std::runtime_error);
    bool rebuilt = false;
    std::string reason;
    auto g =
        dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
    EXPECT_TRUE(rebuilt);
    EXPECT_NE(reason.find(at == 0 ? "truncated" : "checksum"), std::string::npos) << reason;
    EXPECT_TRUE(sameClasses(*g, *gridA())) << "the rebuilt grid differs from a fresh build";
    // ... and the file was rewritten: now it loads.
    dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
    EXPECT_FALSE(rebuilt) << reason;
  }
  // Garbage that is not a grid file at all. This was once "rebuilt" over; but a file at the
  // cache path that is no grid file is the user's (the problem file, a states CSV given as
  // --grid), so it is now refused and left as it was (docs/formats.md, "Writing files").
  const std::string garbage(10000, 'x');
  dmg::test::writeFile(dir, "grid.dmgc", garbage);
  try {
    dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions());
    ADD_FAILURE() << "a file that is not a grid was rebuilt over";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a dmg grid file"), std::string::npos) << e.what();
  }
  std::ifstream in(path, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
            garbage);
}

// The cache recognises a grid file as the output rule does (detail::holdsKind): a file of
// another kind is refused and named; an empty file or a prefix of the magic (a grid cut short
// after a few bytes) is a grid file that cannot be read, and rebuilt.
TEST(GridValidityChecker, TheCacheRecognisesAGridFileAsTheOutputRuleDoes) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string path = dir + "grid.dmgc";
  const std::string png("\x89PNG\r\n\x1a\n and the rest of an image", 32);
  for (const std::string& head :
       {std::string(), std::string("DMGCS"), std::string("DMGCSPACE\0\0", 11), png,
        std::string("DMGTAILS\0\0\0\0\0\0\0\0", 16)}) {
    SCOPED_TRACE(::testing::PrintToString(head));
    dmg::test::writeFile(dir, "grid.dmgc", head);
    const bool grid = dmg::detail::holdsKind(dmg::detail::OutputKind::Grid, head);
    bool rebuilt = false;
    std::string reason;
    try {
      dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
      EXPECT_TRUE(grid) << "a file of another kind was rebuilt over";
      EXPECT_TRUE(rebuilt);
      dmg::loadOrBuildGrid(path, worldA(), robotL(), kBounds, smallOptions(), &rebuilt, &reason);
      EXPECT_FALSE(rebuilt) << reason;  // the rebuilt grid was saved
    } catch (const std::runtime_error& e) {
      EXPECT_FALSE(grid) << e.what();
      const std::string msg = e.what();
      EXPECT_NE(msg.find("not a dmg grid file"), std::string::npos) << msg;
      EXPECT_NE(msg.find(dmg::detail::describeFile(path)), std::string::npos) << msg;
    }
  }
  // Both answers were tried above.
  EXPECT_FALSE(dmg::detail::holdsKind(dmg::detail::OutputKind::Grid, png));
  EXPECT_TRUE(dmg::detail::holdsKind(dmg::detail::OutputKind::Grid, "DMGCS"));
}

// ---- answers, bounds, counters, clearance -----------------------------------------------------

TEST(GridValidityChecker, StatesOutsideTheBoundsAreInvalid) {
  auto si = makeSi(kBounds);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, gridA(), worldA(), robotL());
  si->setStateValidityChecker(checker);
  si->setup();
  ob::ScopedState<ob::SE2StateSpace> s(si);
  s->setXY(2.0, 2.0);
  s->setYaw(0.3);
  ASSERT_TRUE(si->isValid(s.get()));  // free
  for (const auto& xy : std::vector<std::pair<double, double>>{
           {-0.01, 2}, {10.01, 2}, {2, -0.01}, {2, 10.01}, {-5, -5}, {1e9, 2}, {2, -1e300}}) {
    s->setXY(xy.first, xy.second);
    EXPECT_FALSE(si->isValid(s.get())) << xy.first << ", " << xy.second;
    EXPECT_FALSE(checker->isValid(s.get())) << xy.first << ", " << xy.second;
    EXPECT_EQ(checker->clearance(s.get()), 0.0);
    // Outside the grid's box, check() says invalid from the grid too.
    dmg::GridValidityChecker::Source src = dmg::GridValidityChecker::Source::Exact;
    if (!gridA()->spec().containsXY(xy.first, xy.second)) {
      EXPECT_FALSE(checker->check(xy.first, xy.second, 0.3, &src));
      EXPECT_EQ(src, dmg::GridValidityChecker::Source::Grid);
    }
  }
  // NaN coordinates are outside too.
  EXPECT_FALSE(checker->check(std::nan(""), 2.0, 0.0));
  EXPECT_FALSE(checker->check(2.0, 2.0, std::nan("")));
  // On the bounds' edge the state is in bounds: answered by the geometry (free here; only the
  // reference point is bounded, the robot may reach beyond).
  for (const auto& xy :
       std::vector<std::pair<double, double>>{{0, 2}, {10, 2}, {2, 0}, {2, 10}, {0, 0}, {10, 10}}) {
    s->setXY(xy.first, xy.second);
    s->setYaw(0.0);
    EXPECT_TRUE(si->isValid(s.get())) << xy.first << ", " << xy.second;
  }
}

TEST(GridValidityChecker, CountsGridAndFclAnswersAndMatchesFcl) {
  auto si = makeSi(kBounds);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, gridA(), worldA(), robotL());
  si->setStateValidityChecker(checker);
  si->setup();
  const dmg::FclCollisionChecker fcl(worldA().obstacles, robotL().shape);
  EXPECT_EQ(checker->gridAnswers(), 0u);
  EXPECT_EQ(checker->exactAnswers(), 0u);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 10.0), ut(-kTestPi, kTestPi);
  ob::ScopedState<ob::SE2StateSpace> s(si);
  std::uint64_t sawGrid = 0, sawFcl = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), t = ut(rng);
    s->setXY(x, y);
    s->setYaw(t);
    const std::uint64_t g0 = checker->gridAnswers(), f0 = checker->exactAnswers();
    const bool v = checker->isValid(s.get());
    const bool grew = (checker->gridAnswers() - g0) + (checker->exactAnswers() - f0) == 1;
    EXPECT_TRUE(grew);
    sawGrid += checker->gridAnswers() - g0;
    sawFcl += checker->exactAnswers() - f0;
    // Inside the bounds the answer is FCL's, whichever answered.
    EXPECT_EQ(v, !fcl.inCollision(x, y, t)) << x << ", " << y << ", " << t;
    // The class decides the source.
    dmg::GridValidityChecker::Source src;
    checker->check(x, y, t, &src);
    EXPECT_EQ(src == dmg::GridValidityChecker::Source::Exact,
              gridA()->classify(x, y, t) == dmg::CellClass::Band);
  }
  EXPECT_GT(sawGrid, 0u);
  EXPECT_GT(sawFcl, 0u);
  EXPECT_EQ(checker->gridAnswers() + checker->exactAnswers(), 2u * n);  // isValid + check
  checker->resetCounts();
  EXPECT_EQ(checker->gridAnswers(), 0u);
  EXPECT_EQ(checker->exactAnswers(), 0u);
  // clearance() is not counted.
  s->setXY(2, 2);
  checker->clearance(s.get());
  EXPECT_EQ(checker->gridAnswers() + checker->exactAnswers(), 0u);
}

TEST(GridValidityChecker, ClearanceIsFclClearance) {
  auto si = makeSi(kBounds);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, gridA(), worldA(), robotL());
  si->setStateValidityChecker(checker);
  si->setup();
  EXPECT_EQ(checker->getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
  const dmg::FclCollisionChecker fcl(worldA().obstacles, robotL().shape);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 10.0), ut(-kTestPi, kTestPi);
  ob::ScopedState<ob::SE2StateSpace> s(si);
  int positive = 0, zero = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng), y = u(rng), t = ut(rng);
    s->setXY(x, y);
    s->setYaw(t);
    // The 2-D clearance is exact up to the reach (2 r_max by default), the reach beyond it;
    // FCL's distance is the reference.
    const double c = checker->clearance(s.get()), ref = fcl.clearance(x, y, t);
    const double reach = checker->options().clearanceReach;
    EXPECT_DOUBLE_EQ(reach, 2 * checker->robotRadius());
    if (ref < reach) {
      EXPECT_NEAR(c, ref, 1e-9) << x << ", " << y << ", " << t;
    } else {
      EXPECT_EQ(c, reach) << x << ", " << y << ", " << t;
    }
    if (c > 0) {
      ++positive;
      EXPECT_TRUE(checker->isValid(s.get()));
    } else {
      ++zero;
      EXPECT_FALSE(checker->isValid(s.get()));
    }
  }
  EXPECT_GT(positive, 0);
  EXPECT_GT(zero, 0);
  // A known value: the test's L (x in [-1, 1], y in [-0.75, 0.75]) at (2.5, 5.0, 0) is 0.5 m
  // from the block at x = 4 (and 1.25 m below the one at y = 7).
  s->setXY(2.5, 5.0);
  s->setYaw(0.0);
  EXPECT_NEAR(checker->clearance(s.get()), 0.5, 1e-9);
}

// θ is taken mod 2π by every entry point of the C++ API: isValid (whose SO(2) bounds would
// refuse θ = π), check, clearance and the planning context; a NaN heading is invalid.
TEST(GridValidityChecker, AnglesAreTakenModTwoPi) {
  auto si = makeSi(kBounds);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, gridA(), worldA(), robotL());
  si->setStateValidityChecker(checker);
  si->setup();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 10.0), ut(-kTestPi, kTestPi);
  ob::ScopedState<ob::SE2StateSpace> s(si);
  int valid = 0, invalid = 0;
  for (int i = 0; i < 3000; ++i) {
    const double x = u(rng), y = u(rng), t = i % 10 == 0 ? kTestPi : ut(rng);
    const bool reference = checker->check(x, y, t);
    (reference ? valid : invalid)++;
    for (int k = -3; k <= 3; ++k) {
      const double tk = t + 2 * kTestPi * k;
      s->setXY(x, y);
      s->setYaw(tk);
      // θ + 2πk rounds differently from θ: a state within ~1e-15 rad of a grid tie or of
      // touching could differ, which uniform states never are.
      EXPECT_EQ(checker->check(x, y, tk), reference) << x << ", " << y << ", " << tk;
      EXPECT_EQ(checker->isValid(s.get()), reference) << x << ", " << y << ", " << tk;
      EXPECT_NEAR(checker->clearance(x, y, tk), checker->clearance(x, y, t), 1e-9);
    }
  }
  EXPECT_GT(valid, 100);
  EXPECT_GT(invalid, 100);
  s->setXY(5, 5);
  s->setYaw(std::nan(""));
  EXPECT_FALSE(checker->isValid(s.get()));
  EXPECT_FALSE(checker->check(5, 5, std::nan("")));
}

// ---- bad planning inputs ----------------------------------------------------------------------

const std::string kMaps = std::string(DMG_SOURCE_DIR) + "/maps/";

/// bugtrap.cfg's [problem] section with absolute paths, `drop` left out, and `world`/`robot`
/// replaced when given.
std::string problemCfg(const std::string& drop, const std::string& world = "",
                       const std::string& robot = "") {
  const std::vector<std::pair<std::string, std::string>> keys{
      {"robot", robot.empty() ? kMaps + "robots/lshape.yaml" : robot},
      {"world", world.empty() ? kMaps + "worlds/bugtrap.yaml" : world},
      {"start.x", "8.5"},
      {"start.y", "10.0"},
      {"start.theta", "0.0"},
      {"goal.x", "17.0"},
      {"goal.y", "16.0"},
      {"goal.theta", "1.5707963267949"},
      {"volume.min.x", "0.0"},
      {"volume.min.y", "0.0"},
      {"volume.max.x", "20.0"},
      {"volume.max.y", "20.0"}};
  std::string s = "[problem]\n";
  for (const auto& kv : keys)
    if (kv.first != drop) s += kv.first + " = " + kv.second + "\n";
  return s;
}

struct BadInput {
  std::string label, cfg;
  std::vector<std::string> named;  ///< beside the .cfg's own path
};

std::vector<BadInput> badInputs(const std::string& dir) {
  // A ROS map whose image is missing.
  dmg::test::writeFile(dir, "noimage.yaml",
                       "image: missing-image.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n"
                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  return {
      {"missing goal.y", problemCfg("goal.y"), {"goal.y", "missing"}},
      {"missing volume.max.x", problemCfg("volume.max.x"), {"volume.max.x", "missing"}},
      {"missing world key", problemCfg("world"), {"'world'", "missing"}},
      {"missing robot key", problemCfg("robot"), {"'robot'", "missing"}},
      {"missing world file",
       problemCfg("", dir + "no-such-world.yaml"),
       {"no-such-world.yaml", "'world'"}},
      {"missing world mesh",
       problemCfg("", dir + "no_such_planar_env.dae"),
       {"no_such_planar_env.dae", "'world'"}},
      {"missing robot mesh",
       problemCfg("", "", dir + "no_such_robot.dae"),
       {"no_such_robot.dae", "'robot'"}},
      {"missing map image", problemCfg("", dir + "noimage.yaml"), {"missing-image.pgm", "'world'"}},
  };
}

TEST(PlanningBadInputs, LoadProblemNamesTheFileAndTheKey) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  for (const BadInput& b : badInputs(dir)) {
    SCOPED_TRACE(b.label);
    const std::string cfg = dmg::test::writeFile(dir, "bad.cfg", b.cfg);
    std::vector<std::string> named = b.named;
    named.push_back(cfg);
    dmg::test::expectErrorNaming([&] { dmg::loadProblem(cfg); }, named);
  }
  // A missing .cfg.
  dmg::test::expectErrorNaming([&] { dmg::loadProblem(dir + "nowhere.cfg"); },
                               {dir + "nowhere.cfg"});
  // The good one loads (the cases above differ from it only in the key named).
  EXPECT_NO_THROW(dmg::loadProblem(dmg::test::writeFile(dir, "good.cfg", problemCfg(""))));
}

TEST(PlanningBadInputs, PlanAndCheckCommandsNameTheFileAndTheKey) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string states = dmg::test::writeFile(dir, "states.csv", "1,1,0\n");
  for (const BadInput& b : badInputs(dir)) {
    SCOPED_TRACE(b.label);
    const std::string cfg = dmg::test::writeFile(dir, "bad.cfg", b.cfg);
    std::vector<std::string> named = b.named;
    named.push_back(cfg);
    for (const std::string& cmd :
         {"plan --problem " + dmg::test::quoted(cfg) + " --grid " +
              dmg::test::quoted(dir + "g.dmgc") + " --runtime 1",
          "plan --json --problem " + dmg::test::quoted(cfg) + " --grid " +
              dmg::test::quoted(dir + "g.dmgc"),
          "check --problem " + dmg::test::quoted(cfg) + " --states " + dmg::test::quoted(states) +
              " --grid " + dmg::test::quoted(dir + "g.dmgc"),
          "check --checker fcl --problem " + dmg::test::quoted(cfg) + " --states " +
              dmg::test::quoted(states)}) {
      SCOPED_TRACE(cmd);
      const dmg::test::CliRun r = dmg::test::runDmg(dir, cmd);
      EXPECT_NE(r.code, 0);
      EXPECT_NE(r.code, 2) << "exit 2 means 'no solution'; a bad input must fail as an error";
      for (const std::string& p : named)
        EXPECT_NE(r.err.find(p), std::string::npos) << "stderr lacks '" << p << "': " << r.err;
      EXPECT_EQ(r.out.find("x,y,theta"), std::string::npos)
          << "printed a header before failing: " << r.out;
    }
  }
  EXPECT_FALSE(fs::exists(dir + "g.dmgc")) << "a grid was written for a problem that did not load";
  // A missing states file is named too.
  const dmg::test::CliRun r = dmg::test::runDmg(
      dir, "check --checker fcl --problem " + dmg::test::quoted(kMaps + "worlds/bugtrap.cfg") +
               " --states " + dmg::test::quoted(dir + "no-states.csv"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("no-states.csv"), std::string::npos) << r.err;
}

// ---- dmg check and dmg plan on a bundled problem ------------------------------------------------

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(CheckCommand, AgreesWithFclOnEveryLine) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string cfg = kMaps + "worlds/bugtrap.cfg";
  const dmg::Problem p = dmg::loadProblem(cfg);
  const dmg::FclCollisionChecker fcl(p.world.obstacles, p.robot.shape);
  // States with 3 decimals (the CLI echoes them at 17 significant digits, which reads back
  // as the same double): uniform, near the bug trap's walls, and a few outside the bounds.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 20.5), un(5.5, 14.5), ut(-3.14, 3.14);
  std::vector<std::array<double, 3>> states;
  auto round3 = [](double v) { return std::round(v * 1000) / 1000; };
  for (int i = 0; i < 1500; ++i)
    states.push_back({round3(u(rng)), round3(u(rng)), round3(ut(rng))});
  for (int i = 0; i < 1500; ++i)
    states.push_back({round3(un(rng)), round3(un(rng)), round3(ut(rng))});
  std::string csv = "x,y,theta\n# a comment\n";
  for (const auto& s : states) {
    char line[96];
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f\n", s[0], s[1], s[2]);
    csv += line;
  }
  const std::string statesPath = dmg::test::writeFile(dir, "states.csv", csv);
  for (const std::string checker : {"grid", "fcl"}) {
    SCOPED_TRACE(checker);
    const dmg::test::CliRun r = dmg::test::runDmg(
        dir, "check --checker " + checker + " --problem " + dmg::test::quoted(cfg) + " --states " +
                 dmg::test::quoted(statesPath) + " --grid " +
                 dmg::test::quoted(dir + "bugtrap.dmgc"));
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<std::string> lines = splitLines(r.out);
    ASSERT_EQ(lines.size(), states.size() + 1) << r.out.substr(0, 500);
    EXPECT_EQ(lines[0], "x,y,theta,valid,source");
    std::size_t fromGrid = 0, fromFcl = 0, valid = 0, disagreements = 0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const auto& s = states[i];
      double x, y, t;
      char c1, c2, c3;
      std::string rest;
      std::istringstream f(lines[i + 1]);
      ASSERT_TRUE(f >> x >> c1 >> y >> c2 >> t >> c3 && c1 == ',' && c2 == ',' && c3 == ',')
          << lines[i + 1];
      std::getline(f, rest);
      EXPECT_NEAR(x, s[0], 1e-9);
      EXPECT_NEAR(y, s[1], 1e-9);
      EXPECT_NEAR(t, s[2], 1e-9);
      const auto comma = rest.find(',');
      ASSERT_NE(comma, std::string::npos) << lines[i + 1];
      const std::string v = rest.substr(0, comma), source = rest.substr(comma + 1);
      ASSERT_TRUE(v == "true" || v == "false") << lines[i + 1];
      ASSERT_TRUE(source == "grid" || source == "exact" || source == "fcl") << lines[i + 1];
      if (checker == "fcl") {
        EXPECT_EQ(source, "fcl") << lines[i + 1];
      }
      (source == "grid" ? fromGrid : fromFcl)++;
      const bool inBounds = s[0] >= p.bounds.minX && s[0] <= p.bounds.maxX &&
                            s[1] >= p.bounds.minY && s[1] <= p.bounds.maxY;
      const bool expected = inBounds && !fcl.inCollision(s[0], s[1], s[2]);
      if ((v == "true") != expected) {
        ++disagreements;
        ADD_FAILURE() << "line " << i + 2 << ": " << lines[i + 1] << ", FCL says "
                      << (expected ? "valid" : "invalid");
      }
      if (!inBounds && checker == "grid") {
        EXPECT_EQ(source, "grid") << lines[i + 1];
      }
      valid += v == "true";
    }
    EXPECT_EQ(disagreements, 0u);
    EXPECT_GT(valid, 0u);
    EXPECT_LT(valid, states.size());
    if (checker == "grid") {
      EXPECT_GT(fromGrid, 0u);
      EXPECT_GT(fromFcl, 0u);
    }
    std::printf("dmg check --checker %s: %zu states, %zu valid, %zu from the grid, %zu from FCL\n",
                checker.c_str(), states.size(), valid, fromGrid, fromFcl);
  }
  // The grid went to --grid, not beside the problem.
  EXPECT_TRUE(fs::exists(dir + "bugtrap.dmgc"));
}

TEST(PlanCommand, JsonSolvesTheBugTrapWithFewFclChecks) {
  const std::string dir = dmg::test::testDir("dmg_gvc_");
  const std::string cfg = kMaps + "worlds/bugtrap.cfg";
  const std::string grid = dir + "bugtrap.dmgc";
  auto mapsFolder = [] {
    std::map<std::string, fs::file_time_type> files;
    for (const auto& e : fs::directory_iterator(kMaps + "worlds"))
      files[e.path().string()] = e.last_write_time();
    return files;
  };
  const auto before = mapsFolder();
  for (int run = 0; run < 2; ++run) {  // the first builds the grid, the second loads it
    SCOPED_TRACE(run);
    const dmg::test::CliRun r =
        dmg::test::runDmg(dir, "plan --json --problem " + dmg::test::quoted(cfg) +
                                   " --runtime 20 --grid " + dmg::test::quoted(grid));
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["command"], "plan");
    EXPECT_EQ(j["checker"], "grid");
    EXPECT_EQ(j["planner"], "rrtconnect");
    EXPECT_TRUE(j["solved"].get<bool>());
    EXPECT_TRUE(j["path_valid"].get<bool>());
    const auto gridChecks = j["grid_checks"].get<std::uint64_t>(),
               fclChecks = j["exact_checks"].get<std::uint64_t>();
    EXPECT_GT(gridChecks + fclChecks, 0u);
    // "Few": FCL answers only states in the near-collision band. Measured over 5 plans of
    // this problem: 0.07% – 2.1% of the checks; bound 10% (5x the worst seen), since the
    // planner is randomised and the band is a thin shell around the obstacles.
    EXPECT_LT(static_cast<double>(fclChecks), 0.10 * static_cast<double>(gridChecks + fclChecks));
    EXPECT_EQ(j["grid_rebuilt"].get<bool>(), run == 0);
    EXPECT_EQ(j["grid_file"], grid);
    ASSERT_GE(j["path"].size(), 2u);
    const auto& first = j["path"].front();
    const auto& last = j["path"].back();
    EXPECT_NEAR(first[0].get<double>(), 8.5, 1e-9);
    EXPECT_NEAR(first[1].get<double>(), 10.0, 1e-9);
    EXPECT_NEAR(last[0].get<double>(), 17.0, 1e-6);
    EXPECT_NEAR(last[1].get<double>(), 16.0, 1e-6);
    // Every waypoint is collision-free for FCL.
    const dmg::Problem p = dmg::loadProblem(cfg);
    const dmg::FclCollisionChecker fcl(p.world.obstacles, p.robot.shape);
    for (const auto& w : j["path"])
      EXPECT_FALSE(fcl.inCollision(w[0].get<double>(), w[1].get<double>(), w[2].get<double>()))
          << w.dump();
    std::printf(
        "dmg plan --json bugtrap (run %d): solve %.3f s, grid %.2f s (%s), %llu grid + %llu fcl "
        "checks (%.2f%% fcl)\n",
        run, j["solve_seconds"].get<double>(), j["grid_seconds"].get<double>(),
        run == 0 ? "built" : "loaded", static_cast<unsigned long long>(gridChecks),
        static_cast<unsigned long long>(fclChecks),
        100.0 * static_cast<double>(fclChecks) / static_cast<double>(gridChecks + fclChecks));
  }
  EXPECT_TRUE(mapsFolder() == before) << "dmg plan --grid wrote into maps/worlds/";
}

}  // namespace

// A map and a robot with --start and --goal are the .cfg's problem without the file: the plan
// starts and ends at the poses given, the default grid sits beside the map (named after the
// robot too), check answers as for the .cfg, and a bad pose names its option.
TEST(PlanCommand, AMapAndARobotNeedNoProblemFile) {
  const std::string dir = dmg::test::testDir("dmg_gvc_map_");
  for (const char* f : {"worlds/bugtrap.yaml", "robots/lshape.yaml"})
    fs::copy_file(kMaps + f, dir + fs::path(f).filename().string());
  const std::string common = " --map " + dmg::test::quoted(dir + "bugtrap.yaml") + " --robot " +
                             dmg::test::quoted(dir + "lshape.yaml") +
                             " --cell 0.1 --orientations 36";
  const dmg::test::CliRun r = dmg::test::runDmg(
      dir, "plan --json" + common +
               " --start 8.5,10,0 --goal 17,16,1.5707963267949 --volume 0,0,20,20 --runtime 20");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_TRUE(j["path_valid"].get<bool>());
  EXPECT_EQ(j["grid_file"], dir + "bugtrap.yaml.lshape.0.1-36.dmgc");
  EXPECT_TRUE(fs::exists(dir + "bugtrap.yaml.lshape.0.1-36.dmgc"));
  ASSERT_GE(j["path"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["path"].front()[0].get<double>(), 8.5);
  EXPECT_DOUBLE_EQ(j["path"].back()[1].get<double>(), 16.0);

  // check --map answers state by state as check --problem does (the same world and robot).
  const std::string states =
      dmg::test::writeFile(dir, "s.csv", "x,y,theta\n8.5,10,0\n6.2,6.2,0\n17,16,1.5\n-1,3,0\n");
  const dmg::test::CliRun byMap = dmg::test::runDmg(
      dir, "check" + common + " --volume 0,0,20,20 --states " + dmg::test::quoted(states));
  const dmg::test::CliRun byCfg = dmg::test::runDmg(
      dir, "check --problem " + dmg::test::quoted(kMaps + "worlds/bugtrap.cfg") +
               " --cell 0.1 --orientations 36 --grid " + dmg::test::quoted(dir + "cfg.dmgc") +
               " --states " + dmg::test::quoted(states));
  ASSERT_EQ(byMap.code, 0) << byMap.err;
  ASSERT_EQ(byCfg.code, 0) << byCfg.err;
  EXPECT_EQ(byMap.out, byCfg.out);
  EXPECT_NE(byMap.out.find("6.2,6.2,0,false"), std::string::npos) << byMap.out;

  // Refusals name the option: a missing goal, a pose of two numbers, a colliding start.
  for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
           {"plan" + common + " --start 8.5,10,0", "--goal"},
           {"plan" + common + " --start 8.5,10 --goal 17,16,0", "--start: expected x,y,theta"},
           {"plan" + common + " --start 6.2,6.2,0 --goal 17,16,0", "collides"},
           // check plans nothing: poses it would ignore are refused, not taken.
           {"check" + common + " --start 8.5,10,0 --states " + dmg::test::quoted(states),
            "--start"}}) {
    const dmg::test::CliRun bad = dmg::test::runDmg(dir, args);
    EXPECT_NE(bad.code, 0) << args;
    EXPECT_NE(bad.err.find(words), std::string::npos) << args << ": " << bad.err;
  }
}
