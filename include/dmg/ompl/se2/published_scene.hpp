// The current GridScene of a world that changes, published whole (LiveGrid, live_grid.hpp,
// is the publisher that follows a map's edits). Readers are never blocked by a publication
// and never see half a scene:
//   * a scene is immutable, and is freed only when no reader holds it (shared ownership);
//   * publish() sets the current scene and then its version (sequentially consistent), under
//     a mutex that readers take only when the version moved;
//   * a query (GridValidityChecker) reads the version first, takes the scene of that version
//     or a later one, and answers wholly from it. So a query that starts after publish()
//     returned reads the new version and answers for the new world; a query that overlaps a
//     publication answers for the old world or the new one, whole.
// The fast path of a query is one atomic load and a compare against a thread-local cache of
// (publisher, version, scene), so a live checker costs a fixed checker's time but for that
// load: 1.08× on one thread and 0.98× on two (medians of 7 interleaved rounds of 2·10⁶
// uniform states on the warehouse's planning grid, bench/bench_live_checker, 2 shared cores). The
// price: a thread keeps the scene of its last query alive until its next query of any published
// scene (or its exit), so at most one old scene per idle thread stays in memory.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "dmg/ompl/se2/grid_scene.hpp"

namespace dmg {

class PublishedScene {
 public:
  /// `first` is current until the first publish().
  explicit PublishedScene(std::shared_ptr<const GridScene> first);
  PublishedScene(const PublishedScene&) = delete;
  PublishedScene& operator=(const PublishedScene&) = delete;
  virtual ~PublishedScene() = default;

  /// The current scene, kept alive by the pointer (takes the mutex: for holding a scene across
  /// queries, as a motion check does, not for every query).
  std::shared_ptr<const GridScene> scene() const;
  /// The scene a query starting now reads: valid until this thread's next acquire() of any
  /// published scene (the thread-local cache above). GridValidityChecker's hot path.
  const GridScene& acquire() const;
  /// The current scene's version.
  std::uint64_t version() const { return version_.load(); }

 protected:
  /// Makes `next` current; its version must exceed the current one (std::invalid_argument).
  void publish(std::shared_ptr<const GridScene> next);

 private:
  const std::uint64_t id_;    ///< unique for the process's life: the cache's key
  mutable std::mutex mutex_;  ///< guards current_
  std::shared_ptr<const GridScene> current_;
  std::atomic<std::uint64_t> version_;
};

}  // namespace dmg
