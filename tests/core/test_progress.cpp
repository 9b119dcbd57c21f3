#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "dmg/core/progress.hpp"

using dmg::Progress;

namespace {

/// Points fd 2 at a pseudo-terminal so Progress believes it draws on a TTY, and collects
/// what it draws. A reader thread drains the terminal so a writer can never block on it.
class PtyStderr {
 public:
  PtyStderr() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return;
    const char* name = ptsname(master_);
    slave_ = name ? open(name, O_RDWR | O_NOCTTY) : -1;
    if (slave_ < 0) return;
    termios raw{};
    tcgetattr(slave_, &raw);
    cfmakeraw(&raw);  // bytes as written: no "\n" → "\r\n"
    tcsetattr(slave_, TCSANOW, &raw);
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    dup2(slave_, STDERR_FILENO);
    reader_ = std::thread([this] {
      char buffer[4096];
      pollfd p{master_, POLLIN, 0};
      while (true) {
        if (poll(&p, 1, 50) > 0) {
          const ssize_t n = read(master_, buffer, sizeof buffer);
          if (n <= 0) break;
          output_.append(buffer, static_cast<std::size_t>(n));
        } else if (stopping_) {
          break;  // 50 ms of silence after stderr was restored: everything has arrived
        }
      }
    });
  }
  ~PtyStderr() {
    stop();
    if (slave_ >= 0) close(slave_);
    if (master_ >= 0) close(master_);
  }
  bool ok() const { return saved_ >= 0; }

  /// Restores stderr and returns everything written to the terminal.
  std::string stop() {
    if (saved_ < 0) return output_;
    std::fflush(stderr);
    dup2(saved_, STDERR_FILENO);
    close(saved_);
    saved_ = -1;
    stopping_ = true;
    reader_.join();
    return output_;
  }

 private:
  int master_ = -1, slave_ = -1, saved_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread reader_;
  std::string output_;
};

std::size_t count(const std::string& s, char c) {
  std::size_t n = 0;
  for (char x : s) n += x == c;
  return n;
}

/// A time source the test moves by hand (milliseconds after an arbitrary epoch).
class FakeClock {
 public:
  void set(long ms) { ms_ = ms; }
  Progress::Clock source() {
    return [this] {
      return std::chrono::steady_clock::time_point(std::chrono::milliseconds(ms_.load()));
    };
  }

 private:
  std::atomic<long> ms_{0};
};

void advanceFromThreads(Progress& progress, int threads, int perThread) {
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int i = 0; i < perThread; ++i) progress.advance();
    });
  for (std::thread& t : pool) t.join();
}

}  // namespace

GTEST_TEST(Progress, PrintsNothingWhenStderrIsNotATerminal) {
  testing::internal::CaptureStderr();  // fd 2 becomes a file for the duration
  {
    Progress progress("work", 10);
    EXPECT_FALSE(progress.active());
    for (int i = 0; i < 10; ++i) progress.advance();
    progress.finish();
    EXPECT_EQ(progress.done(), 10u);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

GTEST_TEST(Progress, AlwaysDrawsWhenStderrIsNotATerminal) {
  testing::internal::CaptureStderr();
  {
    Progress progress("piped", 2, true, dmg::ProgressOutput::Always);
    EXPECT_TRUE(progress.active());
    progress.advance(2);
  }
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out.rfind("\rpiped [", 0), 0u) << out;
  EXPECT_NE(out.find("] 100%  "), std::string::npos) << out;
  // Disabled wins over Always.
  testing::internal::CaptureStderr();
  { Progress("off", 2, false, dmg::ProgressOutput::Always).advance(2); }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

GTEST_TEST(Progress, ConcurrentAdvanceCountsEveryUnit) {
  Progress progress("work", 80000);
  advanceFromThreads(progress, 8, 10000);
  EXPECT_EQ(progress.done(), 80000u);
  progress.advance(5);
  EXPECT_EQ(progress.done(), 80005u);
}

GTEST_TEST(Progress, DisabledIsSilentEvenOnATerminal) {
  PtyStderr pty;
  if (!pty.ok()) GTEST_SKIP() << "no pseudo-terminal available";
  {
    Progress progress("quiet", 3, false);
    EXPECT_FALSE(progress.active());
    progress.advance(3);
  }
  EXPECT_EQ(pty.stop(), "");
}

GTEST_TEST(Progress, DrawsBarPercentAndTimeOnATerminal) {
  PtyStderr pty;
  if (!pty.ok()) GTEST_SKIP() << "no pseudo-terminal available";
  // A fake clock: which frames are drawn depends on the times set here, never on the machine.
  FakeClock clock;
  {
    Progress progress("label", 4, true, clock.source());
    EXPECT_TRUE(progress.active());
    clock.set(50);
    progress.advance(2);  // 50 ms after the first frame: not drawn
    clock.set(99);
    progress.advance(0);  // 99 ms: still not
    clock.set(100);
    progress.advance(0);  // 100 ms: drawn, 50 %, 0.1 s
    clock.set(160);
    progress.advance(2);  // 60 ms after that frame: not drawn
    clock.set(260);
    progress.finish();  // the final frame is drawn whatever the time: 100 %, 0.3 s
    progress.finish();  // once only
  }                     // and the destructor adds nothing
  const std::string out = pty.stop();
  EXPECT_EQ(out, "\rlabel [" + std::string(30, '.') + "]   0%  0.0 s" +  //
                     "\rlabel [" + std::string(15, '#') + std::string(15, '.') + "]  50%  0.1 s" +
                     "\rlabel [" + std::string(30, '#') + "] 100%  0.3 s\n")
      << out;
}

GTEST_TEST(Progress, TheSteadyClockDrawsStartAndFinal) {
  // The default clock, for what does not depend on timing: the first and the final frame.
  PtyStderr pty;
  if (!pty.ok()) GTEST_SKIP() << "no pseudo-terminal available";
  {
    Progress progress("label", 4);
    progress.advance(4);
  }
  const std::string out = pty.stop();
  EXPECT_EQ(out.rfind("\rlabel [" + std::string(30, '.') + "]   0%  0.0 s", 0), 0u) << out;
  const std::string last = out.substr(out.rfind('\r'));
  EXPECT_TRUE(std::regex_match(last, std::regex("\rlabel \\[#{30}\\] 100%  [0-9]+\\.[0-9] s\n")))
      << last;
  EXPECT_EQ(count(out, '\n'), 1u) << out;
}

GTEST_TEST(Progress, ConcurrentAdvanceWhileDrawing) {
  PtyStderr pty;
  if (!pty.ok()) GTEST_SKIP() << "no pseudo-terminal available";
  std::size_t done = 0;
  {
    FakeClock clock;
    Progress progress("busy", 400, true, clock.source());
    advanceFromThreads(progress, 8, 50);
    clock.set(110);  // the next advance draws, whichever thread it is on
    progress.advance(0);
    done = progress.done();
  }
  EXPECT_EQ(done, 400u);
  const std::string out = pty.stop();
  EXPECT_EQ(count(out, '\n'), 1u) << out;
  EXPECT_NE(out.find("] 100%  "), std::string::npos) << out;
}
