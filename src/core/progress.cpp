// Progress bar on stderr: "label [#####.....]  42%  3.1 s", redrawn in place with '\r'.
#include "dmg/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace dmg {

namespace {
constexpr int kBarWidth = 30;
constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
}  // namespace

Progress::Progress(std::string label, std::size_t total, bool enabled, ProgressOutput output)
    : Progress(
          std::move(label), total, enabled, [] { return std::chrono::steady_clock::now(); },
          output) {}

Progress::Progress(std::string label, std::size_t total, bool enabled, Clock clock,
                   ProgressOutput output)
    : label_(std::move(label)),
      total_(total),
      clock_(std::move(clock)),
      active_(enabled && (output == ProgressOutput::Always || isatty(STDERR_FILENO))),
      start_(clock_()),
      lastDraw_(start_) {
  if (active_) draw(0);  // show at once that work has started
}

Progress::~Progress() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; a lost progress line is harmless
  }
}

void Progress::advance(std::size_t units) {
  done_.fetch_add(units, std::memory_order_relaxed);
  if (!active_) return;
  // Workers never wait on the bar: whoever holds the mutex draws, the others move on.
  std::unique_lock<std::mutex> lock(drawMutex_, std::try_to_lock);
  if (!lock || finished_) return;
  const auto now = clock_();
  if (now - lastDraw_ < kRedrawInterval) return;
  lastDraw_ = now;
  draw(done_.load(std::memory_order_relaxed));
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(drawMutex_);
  if (finished_) return;
  finished_ = true;
  if (!active_) return;
  draw(done_.load());
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void Progress::draw(std::size_t units) {
  const double fraction =
      total_ == 0 ? 1.0
                  : static_cast<double>(std::min(units, total_)) / static_cast<double>(total_);
  const int filled = static_cast<int>(fraction * kBarWidth);
  const double seconds = std::chrono::duration<double>(clock_() - start_).count();
  const std::string bar = std::string(filled, '#') + std::string(kBarWidth - filled, '.');
  // One fprintf per frame so a frame reaches the terminal in one piece.
  std::fprintf(stderr, "\r%s [%s] %3d%%  %.1f s", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100), seconds);
  std::fflush(stderr);
}

}  // namespace dmg
