// Publishing scenes and reading them through a thread-local cache (see the header).
#include "dmg/ompl/se2/published_scene.hpp"

#include <stdexcept>

namespace dmg {

namespace {

std::atomic<std::uint64_t> nextPublisherId{1};

/// The thread's last scene (one slot: a thread that alternates between two publishers only
/// takes the mutex more often).
struct SceneCache {
  std::uint64_t owner = 0;
  std::uint64_t version = 0;
  std::shared_ptr<const GridScene> scene;
};
thread_local SceneCache sceneCache;

}  // namespace

PublishedScene::PublishedScene(std::shared_ptr<const GridScene> first)
    : id_(nextPublisherId.fetch_add(1)),
      current_(std::move(first)),
      version_(current_ ? current_->version() : 0) {
  if (!current_) throw std::invalid_argument("PublishedScene: no scene");
}

std::shared_ptr<const GridScene> PublishedScene::scene() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

const GridScene& PublishedScene::acquire() const {
  SceneCache& cache = sceneCache;
  if (cache.owner == id_ && cache.version == version_.load()) return *cache.scene;
  std::lock_guard<std::mutex> lock(mutex_);
  cache.scene = current_;  // at least as new as the version read above
  cache.owner = id_;
  cache.version = current_->version();
  return *cache.scene;
}

void PublishedScene::publish(std::shared_ptr<const GridScene> next) {
  if (!next) throw std::invalid_argument("PublishedScene::publish: no scene");
  std::lock_guard<std::mutex> lock(mutex_);
  if (next->version() <= current_->version())
    throw std::invalid_argument("PublishedScene::publish: version " +
                                std::to_string(next->version()) + " does not follow the current " +
                                std::to_string(current_->version()));
  current_ = std::move(next);
  version_.store(current_->version());
}

}  // namespace dmg
