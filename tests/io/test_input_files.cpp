// The input rule (core/detail/input_file.hpp) in every reader: a FIFO or a directory where a
// file is expected is refused as "not a regular file" (a FIFO without a writer must not block
// the read), a UTF-8 byte order mark is accepted, and the YAML document checks
// (io/detail/yaml_fields.hpp): duplicate keys, nesting depth, alias bombs.
//
// Every read runs in a forked child under a time limit, so code that blocks on a FIFO fails
// the test instead of hanging it.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "arm/detail/tail_cache.hpp"
#include "core/detail/input_file.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/io/states_file.hpp"
#include "dmg/io/world.hpp"
#include "io/detail/world_detail.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::scratchDir;
using test::writeFile;

/// What `f` throws, run in a forked child: "returned" when it returns, "timed out" (after the
/// child is killed) when it has not finished in 60 s, far beyond any of these small reads.
std::string messageInChild(const std::function<void()>& f) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t child = ::fork();
  if (child < 0) return "fork failed";
  if (child == 0) {
    ::close(fds[0]);
    std::string msg = "returned";
    try {
      f();
    } catch (const std::exception& e) {
      msg = std::string("threw: ") + e.what();
    }
    for (std::size_t done = 0; done < msg.size();) {
      const ssize_t n = ::write(fds[1], msg.data() + done, msg.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string msg;
  bool timedOut = false;
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 60000);
    if (ready == 0) {
      timedOut = true;
      break;
    }
    if (ready < 0) continue;
    char buffer[4096];
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n <= 0) break;
    msg.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timedOut) ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (timedOut) return "timed out";
  return msg;
}

void expectContains(const std::string& msg, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "lacks '" << p << "': " << msg;
}

std::string makeFifo(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
  return path;
}

std::string makeDir(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  EXPECT_EQ(::mkdir(path.c_str(), 0700), 0) << path;
  return path;
}

/// Every reader, by the kind of file it reads; `path` is what it is handed.
struct Reader {
  const char* name;      // the file name to create (its extension picks the reader)
  const char* expected;  // the kind the message says was expected
  std::function<void(const std::string&)> read;
};

std::vector<Reader> readers() {
  return {
      {"w.yaml", "expected a YAML file", [](const std::string& p) { loadWorld(p); }},
      {"r.yaml", "expected a YAML file", [](const std::string& p) { loadRobot(p); }},
      {"p.cfg", "expected a problem file", [](const std::string& p) { loadProblem(p); }},
      {"s.csv", "expected a states file",
       [](const std::string& p) { forEachState(p, [](double, double, double) {}); }},
      {"m.pgm", "expected an image file", [](const std::string& p) { detail::readMapImage(p); }},
      {"m2.pgm", "expected an image file", [](const std::string& p) { detail::readPnm(p); }},
      {"m3.png", "expected an image file", [](const std::string& p) { detail::readMapPng(p); }},
      {"i.png", "expected a PNG image", [](const std::string& p) { readPng(p); }},
      {"a.npy", "expected a .npy array", [](const std::string& p) { readNpy(p); }},
      {"arm.yaml", "expected an arm file", [](const std::string& p) { loadArm(p); }},
      {"t.tails", "expected a tail cache",
       [](const std::string& p) { detail::loadTailCache(p, 0, {}); }},
      {"c.dae", "expected a COLLADA mesh", [](const std::string& p) { loadWorld(p); }},
  };
}

TEST(InputFiles, AFifoWithoutWriterIsRefusedWithoutBlocking) {
  const std::string dir = scratchDir();
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    const std::string path = makeFifo(dir, r.name);
    const std::string msg = messageInChild([&] { r.read(path); });
    expectContains(msg, {"threw: ", path + ": not a regular file (a FIFO); " + r.expected});
  }
}

TEST(InputFiles, ADirectoryIsRefusedAsNotARegularFile) {
  const std::string dir = scratchDir();
  for (const Reader& r : readers()) {
    SCOPED_TRACE(r.name);
    const std::string path = makeDir(dir, r.name);
    const std::string msg = messageInChild([&] { r.read(path); });
    expectContains(msg, {"threw: ", path + ": not a regular file (a directory); " + r.expected});
    // Not the misleading messages the readers gave before.
    EXPECT_EQ(msg.find("magic"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("MiB"), std::string::npos) << msg;
  }
}

TEST(InputFiles, ARosMapWhoseImageIsAFifoIsRefused) {
  const std::string dir = scratchDir();
  const std::string image = makeFifo(dir, "m.pgm");
  const std::string yaml = writeFile(dir, "map.yaml",
                                     "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectContains(messageInChild([&] { loadWorld(yaml); }),
                 {"threw: ", image, "not a regular file (a FIFO)"});
}

TEST(InputFiles, TheInputFileRefusesOverItsBoundAndReadsWhatItOpened) {
  const std::string dir = scratchDir();
  const std::string path = writeFile(dir, "f.txt", std::string(100, 'x'));
  test::expectErrorNaming([&] { detail::InputFile(path, "arm file", 99); },
                          {path, "expected an arm file of at most 99 bytes, got 100 bytes"});
  detail::InputFile f(path, "arm file", 100);
  EXPECT_EQ(f.size(), 100u);
  EXPECT_EQ(f.readAll(), std::string(100, 'x'));
  test::expectErrorNaming([&] { detail::InputFile(dir + "/none", "arm file"); },
                          {dir + "/none: cannot open for reading: "});
}

// ---- a UTF-8 byte order mark ------------------------------------------------------------

const std::string kBom = "\xEF\xBB\xBF";

TEST(InputFiles, ByteOrderMarkIsAcceptedInYaml) {
  const std::string dir = scratchDir();
  const std::string world =
      "bounds: [0, 0, 10, 10]\npolygons:\n  - outer: [[1, 1], [3, 1], [3, 4], [1, 4]]\n";
  const World a = loadWorld(writeFile(dir, "a.yaml", world));
  const World b = loadWorld(writeFile(dir, "b.yaml", kBom + world));
  EXPECT_NEAR(area(a.obstacles), 6.0, 1e-12);
  EXPECT_EQ(geometryDigest(a.obstacles), geometryDigest(b.obstacles));

  const std::string robot =
      "type: polygon\npoints: [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]\n";
  const Robot ra = loadRobot(writeFile(dir, "ra.yaml", robot));
  const Robot rb = loadRobot(writeFile(dir, "rb.yaml", kBom + robot));
  EXPECT_NEAR(area(ra.shape), 0.5, 1e-12);
  EXPECT_EQ(geometryDigest(ra.shape), geometryDigest(rb.shape));

  const std::string arm = "type: revolute\nstops: 4\nlinks: [0.2, 0.1]\n";
  const Arm aa = loadArm(writeFile(dir, "aa.yaml", arm));
  const Arm ab = loadArm(writeFile(dir, "ab.yaml", kBom + arm));
  ASSERT_EQ(aa.segments.size(), 1u);
  ASSERT_EQ(ab.segments.size(), 1u);
  EXPECT_EQ(aa.segments[0].describe(), ab.segments[0].describe());
  // A BOM in the middle is no BOM: it is refused, not silently dropped.
  EXPECT_NE(messageInChild([&] {
              loadArm(writeFile(dir, "ac.yaml", arm + kBom + "x: 1\n"));
            }).find("threw: "),
            std::string::npos);
}

TEST(InputFiles, ByteOrderMarkIsAcceptedInACfg) {
  const std::string dir = scratchDir();
  writeFile(dir, "w.yaml",
            "bounds: [-10, -10, 10, 10]\npolygons:\n  - outer: [[1, 1], [2, 1], [2, 2], [1, 2]]\n");
  writeFile(dir, "r.yaml", "type: circle\nradius: 0.25\n");
  const std::string cfg =
      "[problem]\nname = Bom\nrobot = r.yaml\nworld = w.yaml\nstart.x = -5\nstart.y = -4.5\n"
      "goal.x = 5\ngoal.y = 6\ngoal.theta = 0.8\nvolume.min.x = -10\nvolume.min.y = -10\n"
      "volume.max.x = 10\nvolume.max.y = 10\n[planner]\nrrt=\nrrt.range = 5\n";
  const Problem a = loadProblem(writeFile(dir, "a.cfg", cfg));
  const Problem b = loadProblem(writeFile(dir, "b.cfg", kBom + cfg));
  EXPECT_EQ(a.name, "Bom");
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.start.x, a.start.x);
  EXPECT_EQ(b.goal.theta, a.goal.theta);
  EXPECT_EQ(b.bounds.maxY, a.bounds.maxY);
  ASSERT_EQ(b.planners.size(), 1u);
  EXPECT_EQ(b.planners[0].type, "rrt");
  EXPECT_EQ(b.planners[0].line, a.planners[0].line);  // the BOM moves no line
  EXPECT_EQ(geometryDigest(b.world.obstacles), geometryDigest(a.world.obstacles));
}

TEST(InputFiles, ByteOrderMarkIsAcceptedInAStatesFile) {
  const std::string dir = scratchDir();
  const auto states = [](const std::string& path) {
    std::vector<double> v;
    forEachState(path, [&](double x, double y, double t) { v.insert(v.end(), {x, y, t}); });
    return v;
  };
  const std::string rows = "1,2,0.5\n-3.25,4,1\n";
  const std::vector<double> plain = states(writeFile(dir, "a.csv", "x,y,theta\n" + rows));
  ASSERT_EQ(plain.size(), 6u);
  EXPECT_EQ(plain[3], -3.25);
  EXPECT_EQ(states(writeFile(dir, "b.csv", kBom + "x,y,theta\n" + rows)),
            plain);                                                // before a header
  EXPECT_EQ(states(writeFile(dir, "c.csv", kBom + rows)), plain);  // before a number
}

// ---- YAML document checks ---------------------------------------------------------------

TEST(InputFiles, DuplicateKeysAreRefusedNamingBothLines) {
  const std::string dir = scratchDir();
  const auto refused = [&](const std::string& name, const std::string& yaml, const std::string& key,
                           int first, int second,
                           const std::function<void(const std::string&)>& read) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(dir, name, yaml);
    expectContains(messageInChild([&] { read(path); }),
                   {"threw: ", path + ": key '" + key + "' appears twice in one mapping, at line " +
                                   std::to_string(first) + " and line " + std::to_string(second)});
  };
  const auto world = [](const std::string& p) { loadWorld(p); };
  refused("top.yaml",
          "polygons: []\nbounds: [0, 0, 1, 1]\npolygons:\n  - outer: [[0, 0], [1, 0], [0, 1]]\n",
          "polygons", 1, 3, world);
  refused("nested.yaml",
          "bounds: [0, 0, 9, 9]\npolygons:\n  - outer: [[0, 0], [1, 0], [0, 1]]\n"
          "    outer: [[5, 5], [6, 5], [5, 6]]\n",
          "outer", 3, 4, world);
  refused("ros.yaml",
          "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nresolution: 0.05\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
          "resolution", 2, 4, world);
  refused("robot.yaml", "type: circle\nradius: 0.25\nradius: 1\n", "radius", 2, 3,
          [](const std::string& p) { loadRobot(p); });
  refused("arm.yaml", "type: revolute\nstops: 4\nlinks: [0.2, 0.1]\nstops: 8\n", "stops", 2, 4,
          [](const std::string& p) { loadArm(p); });
  // The same key in two different mappings is fine.
  EXPECT_NO_THROW(loadWorld(writeFile(dir, "ok.yaml",
                                      "bounds: [0, 0, 9, 9]\npolygons:\n"
                                      "  - outer: [[0, 0], [1, 0], [0, 1]]\n"
                                      "  - outer: [[5, 5], [6, 5], [5, 6]]\n")));
}

TEST(InputFiles, AnAliasBombIsRefused) {
  // Ten aliases of ten aliases, nine levels: 10^10 scalars if expanded; under 500 bytes.
  std::string yaml = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    yaml += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) yaml += (j ? ", *l" : "*l") + std::to_string(i - 1);
    yaml += "]\n";
  }
  const std::string dir = scratchDir();
  const std::string world = writeFile(dir, "bomb.yaml", yaml + "polygons: *l9\n");
  expectContains(messageInChild([&] { loadWorld(world); }),
                 {"threw: ", world + ": ", "refusing an alias bomb"});
  const std::string arm = writeFile(dir, "armbomb.yaml", yaml + "type: revolute\n");
  expectContains(messageInChild([&] { loadArm(arm); }),
                 {"threw: ", arm + ": ", "refusing an alias bomb"});
  // An alias that contains itself never ends either.
  const std::string cycle =
      writeFile(dir, "cycle.yaml", "bounds: [0, 0, 1, 1]\npolygons: &a [*a]\n");
  expectContains(messageInChild([&] { loadWorld(cycle); }),
                 {"threw: ", cycle + ": ", "nesting deeper than 64 levels"});
  // Aliases that repeat a little are fine: the same square twice.
  const World w = loadWorld(writeFile(dir, "reuse.yaml",
                                      "bounds: [0, 0, 9, 9]\n"
                                      "polygons:\n  - outer: &sq [[0, 0], [1, 0], [1, 1], [0, 1]]\n"
                                      "  - outer: *sq\n"));
  EXPECT_NEAR(area(w.obstacles), 1.0, 1e-12);
}

TEST(InputFiles, DeepNestingIsNamed) {
  const std::string dir = scratchDir();
  // 100 levels: yaml-cpp parses it, our bound refuses it, with the line where it goes too deep.
  std::string block = "polygons:\n";
  for (int i = 0; i < 100; ++i) block += std::string(2 * i + 2, ' ') + "- \n";
  const std::string deep = writeFile(dir, "deep.yaml", block);
  expectContains(messageInChild([&] { loadWorld(deep); }),
                 {"threw: ", deep + ": line ", "nesting deeper than 64 levels"});
  // 1000 levels: past yaml-cpp's own guard, which said only "bad file".
  const std::string flow = writeFile(
      dir, "flow.yaml", "polygons: " + std::string(1000, '[') + std::string(1000, ']') + "\n");
  const std::string msg = messageInChild([&] { loadWorld(flow); });
  expectContains(msg, {"threw: ", flow + ": line 1: nesting deeper than 64 levels"});
  EXPECT_EQ(msg.find("bad file"), std::string::npos) << msg;
  const std::string robot =
      writeFile(dir, "deep_robot.yaml", "type: " + std::string(1000, '{') + "\n");
  expectContains(messageInChild([&] { loadRobot(robot); }),
                 {"threw: ", robot + ": line ", "nesting deeper than 64 levels"});
}

}  // namespace
}  // namespace dmg
