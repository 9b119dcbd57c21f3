// estimateCspaceMemory: what is asserted and what is only measured.
//
// Asserted (deterministic, through the library's own counts): the estimate's result part is
// exactly the bytes the built grid holds (its packed classes, 4 bytes per sample of c), and
// CspaceOptions::memoryLimit is the build's gate on the estimate: a limit of estimate.total()
// builds, one byte less is refused with both numbers in the message.
//
// Measured and printed, not asserted (the standards: no RSS bounds; the peak depends on the
// allocator, transparent huge pages and the kernel): the peak resident memory a build really
// reaches against the estimate (docs/results.md quotes the ratios printed here). Those four
// tests are DISABLED_ (~90 s of builds; ctest lists them as disabled, never as passed) and run
// on request: `build/tests/test_cspace_memory --gtest_also_run_disabled_tests
// --gtest_filter='*NearThePeak'`. Measured: estimate/peak 0.948 (rotate, 1500², no c), 0.956
// (rotate, 900², c), 0.948 (dmg, 1500², no c), 0.965 (dmg, 900², c). The peak is measured without
// the estimate's help: each build runs in a forked child, which reports its resident set just
// before the build (VmRSS, /proc/self/status) through a pipe; the kernel reports the child's peak
// resident set (ru_maxrss) to wait4. Their difference is what the build added. The child starts
// from this process's pages (fork keeps them resident), so the baseline is small beside a build of
// a few hundred MB, and nothing else runs in the child. This is its own test program: a fork is
// only safe while no other thread runs, which a single-test process guarantees.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/world.hpp"

namespace {

using namespace dmg;

// A field of /proc/self/status in bytes ("VmRSS:   1234 kB"); 0 when missing.
long statusBytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string name;
  long kb = 0;
  std::string rest;
  while (in >> name) {
    if (name == key) {
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, rest);
  }
  return 0;
}

struct Measured {
  double estimate = 0;  // bytes, estimateCspaceMemory().total()
  double peak = 0;      // bytes the build added to the child's resident set at its peak
};

Measured measureBuild(OverlapMethod method, bool storeOverlap, double cell) {
  const Problem problem = loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/ompl-mazes/normal.cfg");
  CspaceOptions o;
  o.cell = cell;
  o.orientations = 72;
  o.method = method;
  o.storeOverlap = storeOverlap;
  o.threads = 2;  // the estimate counts per-thread buffers: fix the count on any machine
  o.progress = false;
  Measured m;
  m.estimate = static_cast<double>(
      estimateCspaceMemory(problem.world, problem.robot, problem.bounds, o).total());

  int fds[2];
  if (pipe(fds) != 0) return m;
  const pid_t child = fork();
  if (child == 0) {
    close(fds[0]);
    // A small build first: after fork the child maps the shared libraries' code without
    // counting it resident until it runs it, and the first build would count that code
    // (tens of MB of FFTW, Assimp, libstdc++) as its own.
    CspaceOptions small = o;
    small.cell = o.cell * 10;
    buildOverlapGrid(problem.world, problem.robot, problem.bounds, small);
    const long before = statusBytes("VmRSS:");
    const OverlapGrid grid = buildOverlapGrid(problem.world, problem.robot, problem.bounds, o);
    const bool built = grid.classBytes() > 0;
    const long sent = built ? before : -1;
    const ssize_t n = write(fds[1], &sent, sizeof sent);
    _exit(n == static_cast<ssize_t>(sizeof sent) ? 0 : 1);
  }
  close(fds[1]);
  long before = -1;
  const ssize_t got = read(fds[0], &before, sizeof before);
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the build's child failed";
  EXPECT_EQ(got, static_cast<ssize_t>(sizeof before));
  EXPECT_GT(before, 0);
  m.peak = 1024.0 * static_cast<double>(usage.ru_maxrss) -
           static_cast<double>(before);  // ru_maxrss: KiB
  return m;
}

/// The result part of the estimate, counted independently from the grid's shape: 2 bits per
/// sample, packed 4 to a byte, and a float per sample with storeOverlap.
std::size_t resultBytes(const GridSpec& g, bool storeOverlap) {
  return (g.size() + 3) / 4 + (storeOverlap ? g.size() * sizeof(float) : 0);
}

// normal.cfg is a 45 m map: a cell of 0.05 m gives a 900² × 72 grid, 0.03 m 1500² × 72.
void expectEstimateNearPeak(OverlapMethod method, bool storeOverlap, double cell) {
  const Measured m = measureBuild(method, storeOverlap, cell);
  const double ratio = m.estimate / m.peak;
  // Printed for docs/results.md; measured 0.94–1.02 over these four builds.
  std::printf(
      "method %s, storeOverlap %d, cell %.2f m: estimate %.0f MB, measured peak %.0f MB, "
      "estimate/peak %.3f\n",
      method == OverlapMethod::Dmg ? "dmg" : "rotate", storeOverlap ? 1 : 0, cell, m.estimate / 1e6,
      m.peak / 1e6, ratio);
  EXPECT_GT(m.peak, 0) << "the child measured nothing";
}

/// The deterministic part, on a small grid (fast): the estimate's result is what the grid
/// holds, and the memory limit gates the build on the estimate's total to the byte.
void expectCountedLimit(OverlapMethod method, bool storeOverlap) {
  const Problem problem = loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/ompl-mazes/normal.cfg");
  CspaceOptions o;
  o.cell = 0.25;  // 180² × 36
  o.orientations = 36;
  o.method = method;
  o.storeOverlap = storeOverlap;
  o.threads = 2;
  o.progress = false;
  const MemoryEstimate e = estimateCspaceMemory(problem.world, problem.robot, problem.bounds, o);
  const GridSpec g = cspaceGrid(problem.bounds, o);
  EXPECT_EQ(e.result, resultBytes(g, storeOverlap));
  EXPECT_GT(e.working, 0u);
  o.memoryLimit = e.total();
  const OverlapGrid grid = buildOverlapGrid(problem.world, problem.robot, problem.bounds, o);
  EXPECT_EQ(grid.classBytes() + (grid.hasOverlap() ? grid.spec().size() * sizeof(float) : 0),
            e.result);
  EXPECT_EQ(grid.hasOverlap(), storeOverlap);
  o.memoryLimit = e.total() - 1;
  try {
    buildOverlapGrid(problem.world, problem.robot, problem.bounds, o);
    ADD_FAILURE() << "a build over its memory limit by one byte was not refused";
  } catch (const std::runtime_error& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("needs"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allowed"), std::string::npos) << msg;
  }
}

}  // namespace

TEST(CspaceMemory, EstimateIsWhatTheGridHoldsAndTheLimitGatesIt) {
  for (OverlapMethod method : {OverlapMethod::Rotate, OverlapMethod::Dmg})
    for (bool storeOverlap : {false, true}) {
      SCOPED_TRACE(std::string(method == OverlapMethod::Dmg ? "dmg" : "rotate") +
                   (storeOverlap ? ", c" : ", no c"));
      expectCountedLimit(method, storeOverlap);
    }
}

// Measured only (printed): the estimate against the peak resident set of real builds.
// Without the overlap values rotate needs least: a finer grid keeps it above 100 MB.
TEST(CspaceMemory, DISABLED_RotateEstimateIsNearThePeak) {
  expectEstimateNearPeak(OverlapMethod::Rotate, false, 0.03);
}
TEST(CspaceMemory, DISABLED_RotateWithOverlapEstimateIsNearThePeak) {
  expectEstimateNearPeak(OverlapMethod::Rotate, true, 0.05);
}
// Without c, dmg makes no polar spectrum (only c uses it) and needs what rotate needs.
TEST(CspaceMemory, DISABLED_DmgEstimateIsNearThePeak) {
  expectEstimateNearPeak(OverlapMethod::Dmg, false, 0.03);
}
TEST(CspaceMemory, DISABLED_DmgWithOverlapEstimateIsNearThePeak) {
  expectEstimateNearPeak(OverlapMethod::Dmg, true, 0.05);
}

TEST(CspaceMemory, MemoryLimitFromGiB) {
  EXPECT_EQ(dmg::memoryLimitFromGiB(0), 0u);           // the default: 80% of available
  EXPECT_EQ(dmg::memoryLimitFromGiB(1e-12), 1u);       // below a byte: one byte, not the default
  EXPECT_EQ(dmg::memoryLimitFromGiB(1), 1073741824u);  // GiB, not GB
  EXPECT_EQ(dmg::memoryLimitFromGiB(0.5), 536870912u);
}
