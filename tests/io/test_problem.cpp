// Problem files (OMPL.app's .cfg): parsing, every malformed input, and the bundled problems
// in maps/ (they load, and their start and goal are collision-free).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dmg/core/planning_limits.hpp"
#include "dmg/core/se2.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

const char* kWorld =
    "bounds: [-10, -10, 10, 10]\npolygons:\n  - outer: [[1, 1], [2, 1], [2, 2], [1, 2]]\n";
const char* kRobot = "type: circle\nradius: 0.25\n";

std::string problemText(const std::string& replaceKey = "", const std::string& with = "") {
  std::vector<std::pair<std::string, std::string>> keys = {
      {"robot", "robots/disc.yaml ; relative to the .cfg"},
      {"world", "w.yaml"},
      {"start.x", "-5"},
      {"start.y", "-4.5"},
      {"goal.x", "5e0"},
      {"goal.y", "6"},
      {"goal.theta", "0.802851455917"},
      {"volume.min.x", "-10"},
      {"volume.min.y", "-10"},
      {"volume.max.x", "10"},
      {"volume.max.y", "10"}};
  std::string s = "# a test problem\n[problem]\nname = Test\n";
  for (const auto& [k, v] : keys) {
    if (k == replaceKey) {
      if (!with.empty()) s += with + "\n";
      continue;
    }
    s += k + " = " + v + "\n";
  }
  s += "objective = length\n\n[benchmark]\ntime_limit=20.0\nmem_limit=1000.0\nrun_count=30\n"
       "[planner]\nrrt=\nrrt.range = 5\nprm=\n; est=\nrrt.goal_bias = 0.1\n";
  return s;
}

using Params = std::vector<std::pair<std::string, std::string>>;

Params params(const PlannerEntry& e) {
  Params out;
  for (const PlannerParameter& p : e.parameters) out.emplace_back(p.key, p.value);
  return out;
}

/// problemText() with its [planner] section replaced by `planner` (lines after "[planner]").
std::string withPlanners(const std::string& planner) {
  std::string s = problemText();
  return s.substr(0, s.find("[planner]\n")) + "[planner]\n" + planner;
}

/// The line number of the first line of `text` that starts with `prefix`.
int lineOf(const std::string& text, const std::string& prefix) {
  int line = 1;
  for (std::size_t at = 0;; ++line) {
    if (text.compare(at, prefix.size(), prefix) == 0) return line;
    at = text.find('\n', at);
    if (at == std::string::npos) break;
    ++at;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return 0;
}

std::string setUp(const std::string& dir) {
  writeFile(dir, "w.yaml", kWorld);
  std::filesystem::create_directories(dir + "/robots");
  writeFile(dir + "/robots", "disc.yaml", kRobot);
  return dir;
}

/// `text` written as a .cfg is refused with a message naming every part, the file and the line
/// that starts with `lineStart`.
void expectRefusedAtLine(const std::string& dir, const std::string& text,
                         const std::string& lineStart, const std::vector<std::string>& parts) {
  const std::string path = writeFile(dir, "bad.cfg", text);
  std::vector<std::string> all = parts;
  all.push_back(path + ": line " + std::to_string(lineOf(text, lineStart)) + ":");
  expectErrorNaming([&] { loadProblem(path); }, all);
}

TEST(ProblemFile, ReadsEveryField) {
  const std::string dir = setUp(scratchDir());
  const Problem p = loadProblem(writeFile(dir, "p.cfg", problemText()));
  EXPECT_EQ(p.name, "Test");
  EXPECT_EQ(p.source, dir + "/p.cfg");
  EXPECT_DOUBLE_EQ(p.start.x, -5);
  EXPECT_DOUBLE_EQ(p.start.y, -4.5);
  EXPECT_DOUBLE_EQ(p.start.theta, 0);  // absent: 0
  EXPECT_DOUBLE_EQ(p.goal.x, 5);
  EXPECT_DOUBLE_EQ(p.goal.y, 6);
  EXPECT_DOUBLE_EQ(p.goal.theta, 0.802851455917);
  EXPECT_DOUBLE_EQ(p.bounds.minX, -10);
  EXPECT_DOUBLE_EQ(p.bounds.maxY, 10);
  EXPECT_DOUBLE_EQ(p.timeLimit, 20);
  EXPECT_EQ(p.runCount, 30);
  EXPECT_DOUBLE_EQ(p.memLimit, 1000);
  EXPECT_EQ(p.objective, "length");
  EXPECT_FALSE(p.objectiveThreshold.has_value());
  // `rrt.goal_bias` after `prm =` still belongs to the rrt entry: the latest of its type.
  ASSERT_EQ(p.planners.size(), 2u);
  EXPECT_EQ(p.planners[0].type, "rrt");
  EXPECT_EQ(p.planners[0].name, "");
  EXPECT_EQ(params(p.planners[0]), (Params{{"range", "5"}, {"goal_bias", "0.1"}}));
  EXPECT_EQ(p.planners[1].type, "prm");
  EXPECT_TRUE(p.planners[1].parameters.empty());
  EXPECT_NEAR(area(p.world.obstacles), 1.0, 1e-12);
  EXPECT_EQ(p.world.source, dir + "/w.yaml");
  EXPECT_EQ(p.robot.source, dir + "/robots/disc.yaml");
  EXPECT_EQ(p.robot.name, "disc");

  // Without name and [benchmark]/[planner]: the stem, zeros, no planners.
  std::string bare = problemText();
  bare = bare.substr(0, bare.find("\n[benchmark]"));
  bare.replace(bare.find("name = Test\n"), 12, "");
  const Problem q = loadProblem(writeFile(dir, "Bare.cfg", bare));
  EXPECT_EQ(q.name, "Bare");
  EXPECT_EQ(q.timeLimit, 0);
  EXPECT_EQ(q.memLimit, 0);
  EXPECT_EQ(q.runCount, 0);
  EXPECT_TRUE(q.planners.empty());
}

TEST(ProblemFile, Errors) {
  const std::string dir = setUp(scratchDir());
  const auto bad = [&](const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = writeFile(dir, "bad.cfg", text);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expectErrorNaming([&] { loadProblem(path); }, all);
  };
  // line numbers: "# ..." 1, [problem] 2, name 3, robot 4, world 5, start.x 6, start.y 7, ...
  bad(problemText("start.y"), {"[problem] key 'start.y'", "missing", "a number"});
  bad(problemText("start.y", "start.y ="), {"[problem] key 'start.y'", "line 7", "missing"});
  bad(problemText("start.x", "start.x = abc"), {"[problem] key 'start.x'", "line 6", "'abc'"});
  bad(problemText("start.x", "start.x = 1.5m"), {"'start.x'", "'1.5m'"});
  bad(problemText("start.x", "start.x = 1e999"), {"'start.x'", "finite"});
  bad(problemText("volume.max.x"), {"'volume.max.x'", "missing"});
  bad(problemText("volume.max.x", "volume.max.x = -20"), {"volume", "min < max"});
  bad(problemText("world"), {"[problem] key 'world'", "missing"});
  bad(problemText("robot"), {"[problem] key 'robot'", "missing"});
  bad(problemText("world", "world = nowhere.yaml"),
      {"[problem] key 'world'", "line 5", dir + "/nowhere.yaml", "cannot open"});
  bad(problemText("robot", "robot = w.yaml"), {"[problem] key 'robot'", "line 4", "'type'"});
  bad(problemText("goal.x", "goal.x = 1\ngoal.x = 2"),
      {"line 9", "'goal.x'", "repeated", "line 8"});
  bad(problemText("goal.x", "goal.x 1"), {"line 8", "key = value", "'goal.x 1'"});
  bad(problemText("goal.x", "[problem"), {"line 8", "section header"});
  bad("[benchmark]\nrun_count = 3\n", {"section [problem]", "missing"});
  const auto edited = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  bad(edited(problemText(), "run_count=30", "run_count=2.5"),
      {"[benchmark] key 'run_count'", "integer", "'2.5'"});
  bad(edited(problemText(), "time_limit=20.0", "time_limit=-1"),
      {"[benchmark] key 'time_limit'", "seconds in [0, 1e9]", "'-1'"});
  expectErrorNaming([&] { loadProblem(dir + "/none.cfg"); }, {dir + "/none.cfg", "cannot open"});
}

// ---- [planner] entries -----------------------------------------------------------------------

TEST(ProblemFile, RepeatedPlannersAreEntriesInFileOrder) {
  // As OMPL.app's Barriers.cfg: one planner type twice with its own name and parameters.
  const std::string dir = setUp(scratchDir());
  const std::string text = withPlanners(
      "aps=\naps.name=APS1\naps.num_planners=1\naps=\naps.name = APS4\naps.num_planners=4\n"
      "rrt=\nrrt.range=2.5\nRRTConnect =\n; a comment between entries\naps.shortcut = 0\n");
  const Problem p = loadProblem(writeFile(dir, "barriers.cfg", text));
  ASSERT_EQ(p.planners.size(), 4u);
  EXPECT_EQ(p.planners[0].type, "aps");
  EXPECT_EQ(p.planners[0].name, "APS1");
  EXPECT_EQ(params(p.planners[0]), (Params{{"num_planners", "1"}}));
  EXPECT_EQ(p.planners[0].line, lineOf(text, "aps=\naps.name=APS1"));
  EXPECT_EQ(p.planners[1].type, "aps");
  EXPECT_EQ(p.planners[1].name, "APS4");
  // The last line joins the latest aps entry, not the first.
  EXPECT_EQ(params(p.planners[1]), (Params{{"num_planners", "4"}, {"shortcut", "0"}}));
  EXPECT_EQ(p.planners[1].parameters[1].line, lineOf(text, "aps.shortcut"));
  EXPECT_EQ(p.planners[2].type, "rrt");
  EXPECT_EQ(p.planners[2].name, "");
  EXPECT_EQ(params(p.planners[2]), (Params{{"range", "2.5"}}));
  EXPECT_EQ(p.planners[3].type, "rrtconnect");  // read in lower case, as OMPL.app does
  EXPECT_TRUE(p.planners[3].parameters.empty());
}

TEST(ProblemFile, PlannerSectionErrors) {
  const std::string dir = setUp(scratchDir());
  const auto bad = [&](const std::string& planner, const std::string& lineStart,
                       const std::vector<std::string>& parts) {
    const std::string text = withPlanners(planner);
    const std::string path = writeFile(dir, "bad.cfg", text);
    std::vector<std::string> all = parts;
    all.push_back(path + ": line " + std::to_string(lineOf(text, lineStart)) + ":");
    expectErrorNaming([&] { loadProblem(path); }, all);
  };
  bad("rrt.range = 2\nrrt =\n", "rrt.range", {"'rrt.range'", "before its planner", "'rrt ='"});
  // A parameter of another type does not attach to the entry above it.
  bad("prm =\nrrt.range = 2\n", "rrt.range", {"'rrt.range'", "before its planner"});
  bad("rrt =\nrrt.range = 2\nrrt.range = 3\n", "rrt.range = 3",
      {"'rrt.range'", "repeated", "line"});
  bad("rrt =\nrrt.name = A\nrrt.name = B\n", "rrt.name = B", {"'rrt.name'", "repeated"});
  bad("rrt =\nrrt.name =\n", "rrt.name", {"'rrt.name'", "display name"});
  bad("rrt =\n.range = 2\n", ".range", {"'.range'", "planner type before the '.'"});
  bad("rrt =\nrrt. = 2\n", "rrt. =", {"'rrt.'", "parameter name"});
  // Repeating a planner key opens a new entry, which has its own parameters again.
  const Problem ok =
      loadProblem(writeFile(dir, "ok.cfg", withPlanners("rrt=\nrrt.range=1\nrrt=\nrrt.range=2\n")));
  ASSERT_EQ(ok.planners.size(), 2u);
  EXPECT_EQ(params(ok.planners[1]), (Params{{"range", "2"}}));
}

TEST(ProblemFile, BigPlannerSectionsAreReadWhole) {
  // The reader is linear (problem_file.cpp): these took 9 s (1e5 parameters) and past 90 s
  // (4e5) when each parameter scanned its entry's earlier ones. Counts and contents are
  // checked here; the times are in docs, never asserted.
  const std::string dir = setUp(scratchDir());
  constexpr int kParams = 100000, kEntries = 100000;
  std::string planner = "rrt =\n";
  for (int i = 0; i < kParams; ++i)
    planner += "rrt.p" + std::to_string(i) + " = " + std::to_string(i) + "\n";
  for (int i = 0; i < kEntries; ++i) planner += "prm =\n";
  // After 1e5 entries of another type, a parameter still joins the latest rrt entry.
  planner += "rrt.last = end\nprm.max_nearest_neighbors = 8\n";
  const Problem p = loadProblem(writeFile(dir, "big.cfg", withPlanners(planner)));
  ASSERT_EQ(p.planners.size(), 1u + kEntries);
  const PlannerEntry& rrt = p.planners[0];
  ASSERT_EQ(rrt.parameters.size(), kParams + 1u);
  for (int i = 0; i < kParams; i += 9973) {
    EXPECT_EQ(rrt.parameters[i].key, "p" + std::to_string(i));
    EXPECT_EQ(rrt.parameters[i].value, std::to_string(i));
  }
  EXPECT_EQ(rrt.parameters[kParams - 1].key, "p" + std::to_string(kParams - 1));
  EXPECT_EQ(rrt.parameters.back().key, "last");
  EXPECT_EQ(rrt.parameters.back().value, "end");
  for (std::size_t i = 1; i + 1 < p.planners.size(); ++i)
    ASSERT_TRUE(p.planners[i].parameters.empty()) << i;
  EXPECT_EQ(params(p.planners.back()), (Params{{"max_nearest_neighbors", "8"}}));

  // A repeat far down a big entry is found, naming both lines.
  const std::string text = withPlanners(planner + "rrt.p5 = again\n");
  const std::string path = writeFile(dir, "repeat.cfg", text);
  expectErrorNaming(
      [&] { loadProblem(path); },
      {path + ": line " + std::to_string(lineOf(text, "rrt.p5 = again")) + ":", "'rrt.p5'",
       "repeated", "(first at line " + std::to_string(lineOf(text, "rrt.p5 = 5")) + ")"});
}

// ---- limits: what the consumers represent (core/planning_limits.hpp, world.hpp) ------------

TEST(ProblemFile, BudgetsBeyondWhatOmplRepresentsAreRefused) {
  const std::string dir = setUp(scratchDir());
  const auto with = [](const std::string& from, const std::string& to) {
    std::string t = problemText();
    return t.replace(t.find(from), from.size(), to);
  };
  const auto bad = [&](const std::string& text, const std::string& lineStart,
                       const std::vector<std::string>& parts) {
    expectRefusedAtLine(dir, text, lineStart, parts);
  };
  // 1e10 s made every run "fail" in 6 ms: OMPL's deadline overflowed its nanoseconds.
  bad(with("time_limit=20.0", "time_limit=1e10"), "time_limit",
      {"[benchmark] key 'time_limit'", "seconds in [0, 1e9]", "'1e10'", "64-bit nanoseconds"});
  bad(with("mem_limit=1000.0", "mem_limit=1e10"), "mem_limit",
      {"[benchmark] key 'mem_limit'", "megabytes in [0, 1e9]", "'1e10'", "64-bit bytes"});
  bad(with("run_count=30", "run_count=100001"), "run_count",
      {"[benchmark] key 'run_count'", "an integer of runs in [0, 100000]", "'100001'"});
  // The maxima themselves are accepted, as the same constants the CLI uses.
  const Problem p = loadProblem(
      writeFile(dir, "max.cfg",
                with("time_limit=20.0\nmem_limit=1000.0\nrun_count=30",
                     "time_limit=" + std::to_string(kMaxPlanningSeconds) +
                         "\nmem_limit=" + std::to_string(kMaxBenchmarkMemoryMB) +
                         "\nrun_count=" + std::to_string(static_cast<int>(kMaxBenchmarkRuns)))));
  EXPECT_EQ(p.timeLimit, kMaxPlanningSeconds);
  EXPECT_EQ(p.memLimit, kMaxBenchmarkMemoryMB);
  EXPECT_EQ(p.runCount, static_cast<int>(kMaxBenchmarkRuns));
}

TEST(ProblemFile, VolumeAndHeadingsBeyondTheirBoundsAreRefusedWithTheReason) {
  const std::string dir = setUp(scratchDir());
  const auto bad = [&](const std::string& key, const std::string& with,
                       const std::vector<std::string>& parts) {
    const std::string text = problemText(key, with);
    const std::string path = writeFile(dir, "bad.cfg", text);
    std::vector<std::string> all = parts;
    all.push_back(path + ": line " + std::to_string(lineOf(text, with.substr(0, with.find(' ')))) +
                  ":");
    expectErrorNaming([&] { loadProblem(path); }, all);
  };
  // It used to blame the robot's margin (grid) or "set the space's bounds first" (FCL).
  bad("volume.min.x", "volume.min.x = -1e200",
      {"[problem] key 'volume.min.x'", "-9.9999999999999997e+199 m", "beyond +-1e9 m"});
  bad("volume.max.y", "volume.max.y = 1e200", {"'volume.max.y'", "beyond +-1e9 m"});
  // 1e300 is finite, but a double there is 1e284 rad from the next: no heading survives.
  bad("goal.theta", "goal.theta = 1e300",
      {"[problem] key 'goal.theta'", "1.0000000000000001e+300 rad is beyond +-1e6 rad", "spacing",
       "expected an angle within +-1e6 rad"});
  bad("goal.theta", "goal.theta = -2e6", {"'goal.theta'", "-2000000 rad", "beyond +-1e6 rad"});
  // Within the bounds: a big volume reads as written, a big heading is wrapped exactly.
  // Reference: std::remainder (exact) of the same double by kTwoPi, which wrapAngleSo2 uses too;
  // 1e-9 covers its last-bit rounding into [-pi, pi).
  std::string text = problemText("goal.theta", "goal.theta = 1000000");
  text.replace(text.find("volume.min.x = -10"), 18, "volume.min.x = -1e9");
  const Problem p = loadProblem(writeFile(dir, "ok.cfg", text));
  EXPECT_EQ(p.bounds.minX, -1e9);
  EXPECT_NEAR(p.goal.theta, std::remainder(1e6, kTwoPi), 1e-9);
  EXPECT_GE(p.goal.theta, -kPi);
  EXPECT_LT(p.goal.theta, kPi);
}

TEST(ProblemFile, MessagesShowInvisibleBytesEscaped) {
  // A byte order mark inside the file (two files pasted together), a control character and
  // a Latin-1 byte: each quoted as \xHH, never as an invisible character.
  const std::string dir = setUp(scratchDir());
  const auto refused = [&](const std::string& text) {
    const std::string path = writeFile(dir, "bad.cfg", text);
    try {
      loadProblem(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted " << text;
    return std::string();
  };
  const auto printable = [](const std::string& m) {
    for (const char c : m)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
        return false;
    return true;
  };
  std::string m = refused(problemText("goal.x", "\xEF\xBB\xBFgoal.x = 5"));
  EXPECT_NE(m.find("[problem] key '\\xEF\\xBB\\xBFgoal.x': unknown"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  m = refused(problemText("goal.x", "goal.x = 5\x01"));
  EXPECT_NE(m.find("'5\\x01'"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  m = refused(problemText("goal.x",
                          "[pr\xE9"
                          "blem]"));
  EXPECT_NE(m.find("section [pr\\xE9blem]: unknown"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
  m = refused(problemText("goal.x", "\x7f"));
  EXPECT_NE(m.find("got '\\x7F'"), std::string::npos) << m;
  m = refused(withPlanners("rrt =\nrrt.r\xC3\xA4nge = 1\nrrt.r\xC3\xA4nge = 2\n"));
  EXPECT_NE(m.find("'rrt.r\\xC3\\xA4nge': repeated"), std::string::npos) << m;
  EXPECT_TRUE(printable(m)) << m;
}

// ---- unknown keys ----------------------------------------------------------------------------

TEST(ProblemFile, OmplAppOptionalKeysAreAccepted) {
  const std::string dir = setUp(scratchDir());
  std::string text = problemText("goal.theta",
                                 "goal.theta = 0.5\nobjective.threshold = 41.5\n"
                                 "control = kinematic_car\nthreshold = 0.01");
  text.replace(text.find("run_count=30"), 12,
               "run_count=30\noutput = results\nsave_paths = shortest");
  const Problem p = loadProblem(writeFile(dir, "opt.cfg", text));
  EXPECT_EQ(p.objective, "length");
  ASSERT_TRUE(p.objectiveThreshold.has_value());
  EXPECT_DOUBLE_EQ(*p.objectiveThreshold, 41.5);
  EXPECT_DOUBLE_EQ(p.memLimit, 1000);
  EXPECT_DOUBLE_EQ(p.goal.theta, 0.5);
}

TEST(ProblemFile, UnknownKeysAndSectionsAreErrors) {
  // world.hpp's policy: OMPL.app would drop these silently; a typo must not change the problem.
  const std::string dir = setUp(scratchDir());
  const auto bad = [&](const std::string& text, const std::string& lineStart,
                       const std::vector<std::string>& parts) {
    expectRefusedAtLine(dir, text, lineStart, parts);
  };
  bad(problemText("goal.theta", "goal.thetha = 0.8"), "goal.thetha",
      {"[problem] key 'goal.thetha'", "unknown", "expected one of", "goal.theta"});
  bad(problemText("start.y", "start.y = 1\nstart.z = 0"), "start.z",
      {"[problem] key 'start.z'", "unknown"});
  std::string t = problemText();
  bad(t.replace(t.find("run_count=30"), 12, "run_count=30\nruns=5"),
      "runs=", {"[benchmark] key 'runs'", "unknown", "run_count"});
  t = problemText();
  bad(t.replace(t.find("[planner]"), 9, "[planners]"), "[planners]",
      {"section [planners]", "unknown", "[planner]"});
  bad("robot = r.yaml\n[problem]\n", "robot", {"'robot'", "before any section"});
  // Repeats stay errors in [problem] and [benchmark].
  t = problemText();
  bad(t.replace(t.find("mem_limit"), 9, "run_count=1\nmem_limit"), "run_count=30",
      {"[benchmark] key 'run_count'", "repeated (first at line"});
  t = problemText();
  bad(t.replace(t.find("mem_limit=1000.0"), 16, "mem_limit=-1"), "mem_limit",
      {"[benchmark] key 'mem_limit'", "megabytes in [0, 1e9]", "'-1'"});
  bad(problemText("goal.theta", "objective.threshold = short"), "objective.threshold",
      {"[problem] key 'objective.threshold'", "finite number", "'short'"});
}

// ---- the bundled problems ------------------------------------------------------------------

class BundledProblem : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledProblem, LoadsWithCollisionFreeStartAndGoal) {
  const std::string path = std::string(DMG_SOURCE_DIR) + "/maps/" + GetParam();
  const Problem p = loadProblem(path);
  EXPECT_FALSE(p.world.obstacles.empty());
  EXPECT_GT(area(p.robot.shape), 0);
  for (const Pose2& g : {p.start, p.goal}) {
    const PolygonSet placed = transformed(p.robot.shape, g);
    EXPECT_FALSE(intersects(placed, p.world.obstacles))
        << GetParam() << ": robot in collision at (" << g.x << ", " << g.y << ", " << g.theta
        << ")";
    const Box2 b = bounds(placed);
    EXPECT_GE(b.minX, p.bounds.minX);
    EXPECT_GE(b.minY, p.bounds.minY);
    EXPECT_LE(b.maxX, p.bounds.maxX);
    EXPECT_LE(b.maxY, p.bounds.maxY);
    // A clearance of at least half the robot's smaller side all round: the robot grown by it
    // still touches nothing.
    EXPECT_FALSE(intersects(dilate(placed, 0.25), p.world.obstacles)) << GetParam();
  }
  // The volume is the map's own extent.
  EXPECT_DOUBLE_EQ(p.bounds.minX, p.world.extent.minX);
  EXPECT_DOUBLE_EQ(p.bounds.maxX, p.world.extent.maxX);
  EXPECT_DOUBLE_EQ(p.bounds.maxY, p.world.extent.maxY);
  EXPECT_EQ(p.planners.size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Maps, BundledProblem,
                         ::testing::Values("ompl-mazes/normal.cfg", "ompl-mazes/thick.cfg",
                                           "worlds/maze.cfg", "worlds/bugtrap.cfg"));

TEST(BundledMaps, MazeImagesAreTheOmplMazes) {
  // 450 x 450 at 0.1 m: a 45 m square; walls are black pixels, so areas are whole pixels.
  for (const char* name : {"normal", "thick"}) {
    const World w = loadWorld(std::string(DMG_SOURCE_DIR) + "/maps/ompl-mazes/" + name + ".yaml");
    EXPECT_NEAR(w.extent.maxX, 45.0, 1e-9);
    EXPECT_NEAR(w.extent.maxY, 45.0, 1e-9);
    const double pixels = area(w.obstacles) / 0.01;
    EXPECT_NEAR(pixels, std::round(pixels), 1e-6) << name;
    EXPECT_NEAR(pixels, std::string(name) == "normal" ? 127883 : 96771, 0.5) << name;
  }
}

}  // namespace
}  // namespace dmg
