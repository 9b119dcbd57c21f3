// The one rule for every file dmg writes (core/detail/output_file.hpp, docs/formats.md
// "Writing files"): a file of another kind, an input, a directory or a FIFO is never
// overwritten; a symlink's target is written and the link kept; two writers of one path
// leave one complete file, and only the one whose file is in place reports success; a
// writer killed mid-write or stopped by a full disk leaves the old file intact; --force
// overwrites a foreign file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/detail/output_file.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/world.hpp"
#include "support/cli_run.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using test::quoted;
using test::readAll;
using test::runDmg;

const std::string kProblem = std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.cfg";
const std::string kArm = std::string(DMG_SOURCE_DIR) + "/maps/arms/revolute6.yaml";

std::string buildArgs(const std::string& out, int orientations = 8, const std::string& extra = "") {
  return "cspace --problem " + quoted(kProblem) + " --cell 0.2 --orientations " +
         std::to_string(orientations) + " " + extra + " -o " + quoted(out);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// No temporary of the rule is left in `dir`.
void expectNoTemporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
}

void expectRefused(const test::CliRun& r, const std::string& path, const std::string& why) {
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
}

TEST(OutputRule, AFileOfAnotherKindIsNeverOverwritten) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string cfg = dir + "p.cfg", original = readAll(kProblem);
  writeText(cfg, original);
  // The problem file as the output grid, the grid cache, the PNG, the .npy.
  expectRefused(runDmg(dir, buildArgs(cfg)), cfg, "not a grid file");
  EXPECT_EQ(readAll(cfg), original);
  expectRefused(runDmg(dir, "plan --problem " + quoted(kProblem) + " --grid " + quoted(cfg) +
                                " --cell 0.2 --orientations 8 --runtime 1"),
                cfg, "not a dmg grid file");
  EXPECT_EQ(readAll(cfg), original);
  // A states CSV as the grid cache of `dmg check`.
  const std::string states = dir + "states.csv", statesText = "1,1,0\n2,2,0\n";
  writeText(states, statesText);
  expectRefused(runDmg(dir, "check --problem " + quoted(kProblem) + " --grid " + quoted(states) +
                                " --states " + quoted(states)),
                states, "not a dmg grid file");
  EXPECT_EQ(readAll(states), statesText);
  // A .cfg as the tail cache of `dmg ik`: refused, not "rebuilt".
  expectRefused(runDmg(dir, "ik --arm " + quoted(kArm) + " --goal 0.5,0.5,0 --samples 2 --cache " +
                                quoted(cfg)),
                cfg, "not a tail cache");
  EXPECT_EQ(readAll(cfg), original);

  const std::string grid = dir + "g.dmgc";
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  expectRefused(runDmg(dir, "export " + quoted(grid) + " -o " + quoted(cfg)), cfg,
                "not a .npy array");
  expectRefused(runDmg(dir, "render " + quoted(grid) + " -o " + quoted(cfg)), cfg,
                "not a PNG image");
  expectRefused(
      runDmg(dir, "query " + quoted(grid) + " --states " + quoted(states) + " -o " + quoted(cfg)),
      cfg, "not a CSV file");
  EXPECT_EQ(readAll(cfg), original);
  // A grid is not a .npy either (and the message says what the file holds).
  const test::CliRun r =
      runDmg(dir, "export " + quoted(grid) + " --classes -o " + quoted(dir + "other.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  expectRefused(runDmg(dir, buildArgs(dir + "other.npy")), dir + "other.npy", "holds a .npy array");
  expectNoTemporaries(dir);
}

TEST(OutputRule, FilesOfTheirOwnKindAreReplaced) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string grid = dir + "g.dmgc", npy = dir + "g.npy", png = dir + "g.png",
                    csv = dir + "q.csv";
  writeText(dir + "s.csv", "0,0,0\n");
  for (int n : {8, 16}) {  // the second round replaces what the first wrote
    ASSERT_EQ(runDmg(dir, buildArgs(grid, n)).code, 0);
    EXPECT_EQ(loadOverlapGrid(grid).spec().orientations, n);
    ASSERT_EQ(runDmg(dir, "export " + quoted(grid) + " -o " + quoted(npy)).code, 0);
    EXPECT_EQ(readNpy(npy).shape[0], static_cast<std::size_t>(n));
    const test::CliRun r = runDmg(dir, "render " + quoted(grid) + " -o " + quoted(png));
    ASSERT_EQ(r.code, 0) << r.err;
    const test::CliRun q = runDmg(
        dir, "query " + quoted(grid) + " --states " + quoted(dir + "s.csv") + " -o " + quoted(csv));
    ASSERT_EQ(q.code, 0) << q.err;
  }
  writeText(dir + "empty.npy", "");  // an empty file holds nothing to lose
  EXPECT_EQ(runDmg(dir, "export " + quoted(grid) + " -o " + quoted(dir + "empty.npy")).code, 0);
  expectNoTemporaries(dir);
}

TEST(OutputRule, ForceOverwritesAForeignFile) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string cfg = dir + "p.cfg";
  writeText(cfg, readAll(kProblem));
  const test::CliRun r = runDmg(dir, buildArgs(cfg, 8, "--force"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(loadOverlapGrid(cfg).spec().orientations, 8);
}

TEST(OutputRule, AnInputIsNeverTheOutput) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string grid = dir + "g.dmgc";
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  const std::string before = readAll(grid);
  // Even with --force, and through a symlink: refused before anything is written.
  expectRefused(runDmg(dir, "export " + quoted(grid) + " --force -o " + quoted(grid)), grid,
                "same file as an input");
  fs::create_symlink("g.dmgc", dir + "link.npy");
  expectRefused(runDmg(dir, "export " + quoted(grid) + " --force -o " + quoted(dir + "link.npy")),
                dir + "link.npy", "same file as an input");
  EXPECT_EQ(readAll(grid), before);
  EXPECT_EQ(loadOverlapGrid(grid).spec().orientations, 8);
  const std::string cfg = dir + "p.cfg";
  writeText(cfg, readAll(kProblem));
  expectRefused(runDmg(dir, "cspace --problem " + quoted(cfg) +
                                " --cell 0.2 --orientations 8 --force -o " + quoted(cfg)),
                cfg, "same file as an input");
  EXPECT_EQ(readAll(cfg), readAll(kProblem));
  expectNoTemporaries(dir);
}

TEST(OutputRule, ASymlinkIsFollowedAndKept) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string grid = dir + "g.dmgc";
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  fs::create_directories(dir + "real");
  ASSERT_EQ(
      runDmg(dir, "export " + quoted(grid) + " --classes -o " + quoted(dir + "real/a.npy")).code,
      0);
  fs::create_symlink("real/a.npy", dir + "link.npy");
  const test::CliRun r = runDmg(dir, "export " + quoted(grid) + " -o " + quoted(dir + "link.npy"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir + "link.npy"));
  EXPECT_EQ(fs::read_symlink(dir + "link.npy"), "real/a.npy");
  EXPECT_EQ(readAll(dir + "real/a.npy").size(), readAll(dir + "link.npy").size());
  EXPECT_GT(readNpy(dir + "real/a.npy").values.size(), 0u);
  // A dangling symlink: its target is created, the link kept.
  fs::create_symlink("real/new.dmgc", dir + "dangling.dmgc");
  ASSERT_EQ(runDmg(dir, buildArgs(dir + "dangling.dmgc")).code, 0);
  EXPECT_TRUE(fs::is_symlink(dir + "dangling.dmgc"));
  EXPECT_EQ(loadOverlapGrid(dir + "real/new.dmgc").spec().orientations, 8);
  expectNoTemporaries(dir);
  expectNoTemporaries(dir + "real");
}

TEST(OutputRule, NotARegularFileIsRefused) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string grid = dir + "g.dmgc", fifo = dir + "fifo", folder = dir + "folder";
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_directories(folder);
  fs::create_symlink("fifo", dir + "to-fifo.npy");  // like a link to /proc/self/fd/1 on a pipe
  for (const std::string& out : {fifo, folder, dir + "to-fifo.npy"}) {
    expectRefused(runDmg(dir, "export " + quoted(grid) + " --force -o " + quoted(out)), out,
                  "not a regular file");
    expectRefused(runDmg(dir, buildArgs(out, 8, "--force")), out, "not a regular file");
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_TRUE(fs::is_symlink(dir + "to-fifo.npy"));
  // A FIFO as a grid cache: an error, never "rebuilt".
  expectRefused(runDmg(dir, "plan --problem " + quoted(kProblem) + " --grid " + quoted(fifo) +
                                " --cell 0.2 --orientations 8"),
                fifo, "not a regular file");
  EXPECT_TRUE(fs::is_fifo(fifo));
  expectNoTemporaries(dir);
}

/// Waits for `pid`; its exit code, or 128 + the signal.
int waitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

OverlapGrid smallGrid(int orientations) {
  const Problem p = loadProblem(kProblem);
  CspaceOptions o;
  o.cell = 0.2;
  o.orientations = orientations;
  return buildOverlapGrid(p.world, p.robot, p.bounds, o);
}

TEST(OutputRule, OfTwoWritersOnlyTheOneWhoseFileIsInPlaceSucceeds) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string path = dir + "same.dmgc";
  const OverlapGrid a = smallGrid(8), b = smallGrid(16);
  for (int round = 0; round < 4; ++round) {
    fs::remove(path);
    int ready[2], go[2];
    ASSERT_EQ(::pipe(ready), 0);
    ASSERT_EQ(::pipe(go), 0);
    std::vector<pid_t> children;
    for (const OverlapGrid* g : {&a, &b}) {
      const pid_t pid = ::fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {  // claim the output as a command does at its start, then write it at once
        ::close(ready[0]);
        ::close(go[1]);
        int code = 0;
        try {
          detail::claimOutput(path, detail::OutputKind::Grid, "output grid");
          char c = 1;
          (void)!::write(ready[1], &c, 1);
          (void)!::read(go[0], &c, 1);  // both have claimed it: EOF when the parent lets go
          saveOverlapGrid(path, *g);
        } catch (const std::exception&) {
          code = 1;
        }
        ::_exit(code);
      }
      children.push_back(pid);
    }
    ::close(ready[1]);
    ::close(go[0]);
    char c[2];
    for (int got = 0; got < 2;) {  // both children have claimed the path
      const ssize_t n = ::read(ready[0], c, 2);
      ASSERT_GT(n, 0);
      got += static_cast<int>(n);
    }
    ::close(go[1]);
    ::close(ready[0]);
    const int codeA = waitFor(children[0]), codeB = waitFor(children[1]);
    // Exactly one reports success, and the file is complete and that one's.
    EXPECT_EQ((codeA == 0) + (codeB == 0), 1) << codeA << " " << codeB;
    const OverlapGrid in = loadOverlapGrid(path);
    EXPECT_EQ(in.spec().orientations, codeA == 0 ? 8 : 16) << "round " << round;
    expectNoTemporaries(dir);
  }
}

// OutputFiles::commit() is all or nothing: when one target was changed by another writer after
// the claim, none of the run's files is renamed into place (the first used to be).
TEST(OutputRule, SeveralOutputsOfOneRunAreAllOrNothing) {
  const std::string dir = test::testDir("dmg_out_all_");
  const std::string first = dir + "a.csv", second = dir + "b.csv";
  const std::string header = "x,y,theta,valid,source\n";
  writeText(first, header + "old a\n");
  writeText(second, header + "old b\n");
  {
    detail::OutputFiles files;
    writeText(files.reserve(first, detail::OutputKind::Csv, "first"), header + "new a\n");
    writeText(files.reserve(second, detail::OutputKind::Csv, "second"), header + "new b\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a later mtime for the rewrite
    writeText(second, header + "another writer's b\n");
    try {
      files.commit();
      ADD_FAILURE() << "a target rewritten meanwhile was overwritten";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("another process"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(readAll(first), header + "old a\n") << "the first file was renamed into place anyway";
  EXPECT_EQ(readAll(second), header + "another writer's b\n");
  expectNoTemporaries(dir);
}

TEST(OutputRule, TwoCommandsAtOnceLeaveOneCompleteFile) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string path = dir + "same.dmgc";
  for (int round = 0; round < 3; ++round) {
    fs::remove(path);
    std::vector<pid_t> children;
    for (int n : {8, 16}) {
      const pid_t pid = ::fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        const std::string log = dir + "run" + std::to_string(n) + ".txt";
        const std::string command =
            quoted(DMG_CLI) + " " + buildArgs(path, n) + " >" + quoted(log) + " 2>&1";
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
      }
      children.push_back(pid);
    }
    const int code8 = waitFor(children[0]), code16 = waitFor(children[1]);
    ASSERT_TRUE(code8 == 0 || code8 == 1) << code8;
    ASSERT_TRUE(code16 == 0 || code16 == 1) << code16;
    ASSERT_GE((code8 == 0) + (code16 == 0), 1);
    const int n = loadOverlapGrid(path).spec().orientations;  // complete, and someone's
    if (code8 != 0) {
      EXPECT_EQ(n, 16);
    }
    if (code16 != 0) {
      EXPECT_EQ(n, 8);
    }
    for (int k : {8, 16}) {
      if ((k == 8 ? code8 : code16) != 0) {
        EXPECT_NE(readAll(dir + "run" + std::to_string(k) + ".txt").find("another process"),
                  std::string::npos);
      }
    }
    expectNoTemporaries(dir);
  }
}

TEST(OutputRule, AWriterKilledMidWriteLeavesTheOldFileIntact) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string path = dir + "old.npy";
  const std::vector<float> values(1000, 0.5f);
  writeNpy(path, {10, 100}, values.data());
  const std::string before = readAll(path);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // a long write: chunks until it is killed
    try {
      detail::writeOutput(path, detail::OutputKind::Npy, ".npy array", [](std::ostream& out) {
        const std::string chunk(1 << 20, 'x');
        for (int i = 0; i < 100000; ++i) {
          out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
          out.flush();
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      });
    } catch (...) {
    }
    ::_exit(0);
  }
  // Kill it once its temporary holds a few MiB.
  bool writing = false;
  for (int i = 0; i < 2000 && !writing; ++i) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".part-") != std::string::npos &&
          fs::file_size(e.path()) > (4u << 20))
        writing = true;
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(waitFor(pid), 128 + SIGKILL);
  EXPECT_TRUE(writing);
  EXPECT_EQ(readAll(path), before);  // byte for byte
  EXPECT_EQ(readNpy(path).values.size(), 1000u);
}

/// Runs `dmg <args>` in a child whose files may not grow past `bytes` (RLIMIT_FSIZE: a write
/// beyond it fails with EFBIG, as on a full disk); its exit code.
int runDmgWithFileLimit(const std::string& dir, const std::vector<std::string>& args,
                        rlim_t bytes) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::vector<const char*> argv{DMG_CLI};
    for (const std::string& a : args) argv.push_back(a.c_str());
    argv.push_back(nullptr);
    const std::string log = dir + "full.txt";
    (void)!::freopen(log.c_str(), "w", stderr);
    ::execv(DMG_CLI, const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  return waitFor(pid);
}

TEST(OutputRule, AFullDiskLeavesTheOldFileIntact) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string grid = dir + "g.dmgc", npy = dir + "old.npy", png = dir + "old.png";
  ASSERT_EQ(runDmg(dir, buildArgs(grid)).code, 0);
  const std::vector<float> values(16, 0.25f);
  writeNpy(npy, {16}, values.data());
  ASSERT_EQ(runDmg(dir, "render " + quoted(grid) + " -o " + quoted(png)).code, 0);
  const std::string oldNpy = readAll(npy), oldPng = readAll(png);
  ASSERT_GT(oldPng.size(), 1024u);  // the limit below must cut the new one short
  EXPECT_EQ(runDmgWithFileLimit(dir, {"export", grid, "-o", npy}, 1024), 1);
  EXPECT_NE(readAll(dir + "full.txt").find("write failed"), std::string::npos)
      << readAll(dir + "full.txt");
  EXPECT_EQ(readAll(npy), oldNpy);
  EXPECT_EQ(runDmgWithFileLimit(dir, {"render", grid, "--zoom", "3", "-o", png}, 1024), 1);
  EXPECT_EQ(readAll(png), oldPng);  // neither truncated nor deleted
  expectNoTemporaries(dir);
}

TEST(OutputRule, TheLibraryRefusesForeignFilesToo) {
  const std::string dir = test::testDir("dmg_out_");
  const std::string path = dir + "notes.txt";
  writeText(path, "my notes\n");
  const std::vector<float> values(4, 1.0f);
  try {
    writeNpy(path, {4}, values.data());
    ADD_FAILURE() << "overwrote a text file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("it begins 'my notes'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readAll(path), "my notes\n");
  EXPECT_TRUE(detail::holdsKind(detail::OutputKind::Png, "\x89PNG\r\n\x1a\n...."));
  EXPECT_TRUE(
      detail::holdsKind(detail::OutputKind::Grid, "DMGCS"));  // a grid cut short is still ours
  EXPECT_FALSE(detail::holdsKind(detail::OutputKind::Grid, "DMGTAILS"));
  EXPECT_TRUE(
      detail::holdsKind(detail::OutputKind::Csv, "x,y,theta,overlap,class\n1,2,3,0,free\n"));
  EXPECT_FALSE(detail::holdsKind(detail::OutputKind::Csv, "x,y,theta\n"));
}

}  // namespace
}  // namespace dmg
