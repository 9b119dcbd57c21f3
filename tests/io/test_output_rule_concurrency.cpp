// Concurrent writers of one path under the output rule (core/detail/output_file.hpp). What
// the rule promises there, and what these tests check, with N processes (fork: the claims
// and --force are per process, as for N dmg commands) writing different contents:
//  * rule 5, the folder lock: from the temporary's creation to the rename one writer at a
//    time. The writer's callback runs inside that window, so the callbacks never overlap, and
//    the order in which they start is the order of the renames;
//  * rule 1: the file in place is always one writer's complete contents, never a mix;
//  * without claims every writer succeeds, and the file in place is that of the writer whose
//    callback ran last (the last rename);
//  * with claims (claimOutput at the start of each run, as the commands do), a writer whose
//    claimed file another writer replaced meanwhile fails, and the file in place is that of
//    the last writer that reported success; when all claim before any writes, exactly one
//    succeeds;
//  * no `.part-` temporary is left.
//  * threads of one process are one run (the claims are per process), and the lock holds
//    between them too: each opens the folder itself, and flock locks an open file.
// The order is read from a counter in shared memory that each callback increments.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/detail/output_file.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;
using detail::OutputKind;

constexpr int kWriters = 6;
constexpr int kRounds = 12;

/// Shared between the parent and the forked writers.
struct Shared {
  std::atomic<int> inside;     // writers inside the locked window now
  std::atomic<int> maxInside;  // the most seen at once
  std::atomic<int> sequence;   // callbacks started so far
  std::atomic<int> claimed;    // writers that have claimed the path
  int order[kWriters];         // the sequence number of each writer's callback (-1: none)
  int afterClaim[kWriters];    // callbacks started when the writer's claim had returned
  int success[kWriters];       // 1 when writeOutput returned, 0 when it threw
};

Shared* mapShared() {
  void* p =
      ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  return new (p) Shared{};
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writer i's contents: a .npy magic (the rule's kind), then its number, long enough that a
/// mix of two would show.
std::string contentOf(int i) {
  return "\x93NUMPY" + std::string(64 * 1024 + 97 * i, static_cast<char>('a' + i));
}

/// Writer i's write of `path` by the rule: inside the locked window it records how many writers
/// are in it and its place in the order, and writes half, pauses, then the rest, so that a
/// second writer inside the window would have time to show.
void writeSlowly(Shared* s, int i, const std::string& path) {
  const std::string content = contentOf(i);
  detail::writeOutput(path, OutputKind::Npy, "output", [&](std::ostream& out) {
    const int now = ++s->inside;
    for (int seen = s->maxInside.load();
         now > seen && !s->maxInside.compare_exchange_weak(seen, now);) {
    }
    s->order[i] = s->sequence++;
    out.write(content.data(), static_cast<std::streamsize>(content.size() / 2));
    out.flush();
    ::usleep(2000);
    out.write(content.data() + content.size() / 2,
              static_cast<std::streamsize>(content.size() - content.size() / 2));
    --s->inside;
  });
}

std::string temporaryIn(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".part-") != std::string::npos) return e.path().string();
  return {};
}

/// One round: kWriters processes write `path`; with `claim` each claims it first, and with
/// `claimAllFirst` none writes before all have claimed.
void round(Shared* s, const std::string& path, bool claim, bool claimAllFirst) {
  s->inside = 0;
  s->maxInside = 0;
  s->sequence = 0;
  s->claimed = 0;
  for (int i = 0; i < kWriters; ++i) s->order[i] = -1, s->success[i] = 0, s->afterClaim[i] = -1;
  std::vector<pid_t> pids;
  for (int i = 0; i < kWriters; ++i) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int ok = 0;
      try {
        if (claim) detail::claimOutput(path, OutputKind::Npy, "output");
        s->afterClaim[i] = s->sequence.load();
        ++s->claimed;
        while (claimAllFirst && s->claimed.load() < kWriters) ::usleep(100);
        writeSlowly(s, i, path);
        ok = 1;
      } catch (const std::exception&) {
      }
      s->success[i] = ok;
      ::_exit(0);
    }
    pids.push_back(pid);
  }
  for (const pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
}

/// The writer whose callback started last among those that reported success (-1: none).
int lastSuccessful(const Shared* s) {
  int last = -1;
  for (int i = 0; i < kWriters; ++i)
    if (s->success[i] && (last < 0 || s->order[i] > s->order[last])) last = i;
  return last;
}

/// Rule 5: a writer that succeeded had no other successful writer rename between its claim
/// and its own rename (that one's callback started after the claim had returned and before
/// this one's, so the claim saw the file before it was replaced).
void expectNoClaimOverwritten(const Shared* s, int round) {
  for (int w = 0; w < kWriters; ++w) {
    if (!s->success[w]) continue;
    for (int v = 0; v < kWriters; ++v)
      EXPECT_FALSE(v != w && s->success[v] && s->order[v] >= s->afterClaim[w] &&
                   s->order[v] < s->order[w])
          << "round " << round << ": writer " << w << " overwrote the file writer " << v
          << " put in place after " << w << " had claimed the path";
  }
}

class OutputRuleConcurrency : public ::testing::Test {
 protected:
  void SetUp() override {
    shared_ = mapShared();
    ASSERT_NE(shared_, nullptr);
    char tmpl[] = "/tmp/dmg_out_conc_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/same.npy";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    if (shared_) ::munmap(shared_, sizeof(Shared));
  }
  Shared* shared_ = nullptr;
  std::string dir_, path_;
};

TEST_F(OutputRuleConcurrency, WithoutClaimsEveryWriterSucceedsAndTheLastRenameIsInPlace) {
  for (int r = 0; r < kRounds; ++r) {
    round(shared_, path_, false, false);
    EXPECT_EQ(shared_->maxInside.load(), 1)
        << "two writers inside the locked window at once, round " << r;
    for (int i = 0; i < kWriters; ++i)
      EXPECT_EQ(shared_->success[i], 1) << "writer " << i << ", round " << r;
    const int last = lastSuccessful(shared_);
    ASSERT_GE(last, 0);
    EXPECT_EQ(readAll(path_), contentOf(last)) << "round " << r << ": not the last writer's file";
    EXPECT_EQ(temporaryIn(dir_), "") << "round " << r;
  }
}

TEST_F(OutputRuleConcurrency, WithClaimsTheLastWriterThatSucceededIsInPlace) {
  for (int r = 0; r < kRounds; ++r) {
    if (r % 2 == 0) fs::remove(path_);  // claims of a missing path, then of one in place
    round(shared_, path_, true, false);
    EXPECT_EQ(shared_->maxInside.load(), 1) << "round " << r;
    expectNoClaimOverwritten(shared_, r);
    const int last = lastSuccessful(shared_);
    ASSERT_GE(last, 0) << "round " << r << ": no writer succeeded";
    EXPECT_EQ(readAll(path_), contentOf(last)) << "round " << r;
    EXPECT_EQ(temporaryIn(dir_), "") << "round " << r;
  }
}

TEST_F(OutputRuleConcurrency, WhenAllClaimBeforeAnyWritesExactlyOneSucceeds) {
  for (int r = 0; r < kRounds; ++r) {
    if (r % 2 == 0) fs::remove(path_);
    round(shared_, path_, true, true);
    expectNoClaimOverwritten(shared_, r);
    int successes = 0;
    for (int i = 0; i < kWriters; ++i) successes += shared_->success[i];
    EXPECT_EQ(successes, 1) << "round " << r;
    const int last = lastSuccessful(shared_);
    ASSERT_GE(last, 0);
    // The one that succeeded is the first through the lock: the others found its file.
    EXPECT_EQ(shared_->order[last], 0) << "round " << r;
    EXPECT_EQ(readAll(path_), contentOf(last)) << "round " << r;
    EXPECT_EQ(temporaryIn(dir_), "") << "round " << r;
  }
}

TEST_F(OutputRuleConcurrency, ThreadsOfOneProcessAreSerialisedByTheLockToo) {
  for (int r = 0; r < kRounds; ++r) {
    Shared* s = shared_;
    s->inside = 0;
    s->maxInside = 0;
    s->sequence = 0;
    std::vector<std::thread> threads;
    for (int i = 0; i < kWriters; ++i)
      threads.emplace_back([s, i, this] {
        int ok = 0;
        try {
          writeSlowly(s, i, path_);
          ok = 1;
        } catch (const std::exception&) {
        }
        s->success[i] = ok;
      });
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(s->maxInside.load(), 1)
        << "two threads inside the locked window at once, round " << r;
    for (int i = 0; i < kWriters; ++i)
      EXPECT_EQ(s->success[i], 1) << "thread " << i << ", round " << r;
    EXPECT_EQ(readAll(path_), contentOf(lastSuccessful(s))) << "round " << r;
    EXPECT_EQ(temporaryIn(dir_), "") << "round " << r;
  }
}

}  // namespace
}  // namespace dmg
