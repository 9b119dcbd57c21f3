// A progress bar for long work (grid precomputation, convolution, benchmarks), drawn on
// stderr only when stderr is a terminal, so logs and CI output stay clean.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace dmg {

/// Where an enabled bar is drawn: on stderr only when it is a terminal (the default: logs and
/// CI output stay clean), or on stderr whatever it is, for a caller that asked for the bar
/// explicitly (the Python module's build_grid(progress=True) into a notebook's or a log's
/// pipe).
enum class ProgressOutput { Terminal, Always };

class Progress {
 public:
  /// `total` units of work; `enabled` false silences it even on a TTY.
  Progress(std::string label, std::size_t total, bool enabled = true,
           ProgressOutput output = ProgressOutput::Terminal);
  /// The time source of the redraw interval and the seconds shown: steady_clock::now by
  /// default; a test passes a fake clock so that which frames are drawn does not depend on
  /// how fast the machine runs.
  using Clock = std::function<std::chrono::steady_clock::time_point()>;
  Progress(std::string label, std::size_t total, bool enabled, Clock clock,
           ProgressOutput output = ProgressOutput::Terminal);
  ~Progress();  ///< finishes the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Thread-safe; redraws at most every 100 ms.
  void advance(std::size_t units = 1);
  void finish();
  bool active() const { return active_; }
  /// Units advanced so far (may exceed total).
  std::size_t done() const { return done_.load(); }

 private:
  void draw(std::size_t done);
  std::string label_;
  std::size_t total_;
  Clock clock_;
  bool active_;
  std::atomic<std::size_t> done_{0};
  std::mutex drawMutex_;
  std::chrono::steady_clock::time_point start_, lastDraw_;
  bool finished_ = false;
};

}  // namespace dmg
