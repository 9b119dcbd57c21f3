// Shared plumbing of the libFuzzer harnesses (fuzz/README in the top README's "Fuzzing").
//
// The readers take paths, so each harness writes the input to a file in a temporary folder
// of its own process (created once, removed at exit) and calls the reader on it. A
// std::exception is the reader refusing the input: an expected outcome. Anything else —
// a crash, a sanitizer report, a timeout or an allocation above libFuzzer's limit — is a
// finding, and so is an accepted input whose result breaks what the reader promises
// (checked with `expect`, which aborts so libFuzzer records the input).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"

namespace dmg::fuzz {

/// The per-process scratch folder: one per fuzzing process, so parallel jobs (-jobs, -fork)
/// never read each other's files.
class ScratchDir {
 public:
  static ScratchDir& get() {
    static ScratchDir dir;
    return dir;
  }
  const std::string& path() const { return path_; }
  /// Writes `bytes` to `name` inside the folder and returns its path.
  std::string write(const std::string& name, const void* bytes, std::size_t size) const {
    const std::string file = path_ + "/" + name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(size));
    out.close();
    if (!out) die("cannot write " + file);
    return file;
  }
  std::string write(const std::string& name, const std::string& text) const {
    return write(name, text.data(), text.size());
  }

  [[noreturn]] static void die(const std::string& why) {
    std::fprintf(stderr, "fuzz harness: %s\n", why.c_str());
    std::abort();
  }

 private:
  ScratchDir() {
    std::error_code ec;
    const auto base = std::filesystem::temp_directory_path(ec);
    std::string tmpl = (ec ? std::string("/tmp") : base.string()) + "/dmg-fuzz-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) die("cannot create a scratch folder from " + tmpl);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);  // best effort: a crash leaves it for inspection
  }
  std::string path_;
};

/// Runs `read`; a std::exception is the reader refusing the input and is swallowed (printed
/// with DMG_FUZZ_VERBOSE=1 set, to see how far a corpus file gets: `fuzz_dmgc FILE`).
template <class F>
void expectRefusalOrSuccess(F&& read) {
  static const bool verbose = std::getenv("DMG_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "accepted\n");
  } catch (const std::exception& e) {
    // Refused with a message: what a hostile or broken file should get.
    if (verbose) std::fprintf(stderr, "refused: %s\n", e.what());
  }
}

/// A promise of an accepted input broken: report it as a finding.
inline void expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz harness: accepted input breaks a promise: %s\n", what);
    std::abort();
  }
}

inline bool finite(const Point2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

/// Geometry a reader hands out must be finite: every later computation (bounds, grids,
/// rasters) assumes it.
inline void expectFinite(const PolygonSet& polygons, const char* what) {
  for (const Polygon& poly : polygons) {
    for (const Point2& p : poly.outer) expect(finite(p), what);
    for (const Ring& hole : poly.holes)
      for (const Point2& p : hole) expect(finite(p), what);
  }
}

inline void expectFinite(const Box2& box, const char* what) {
  expect(std::isfinite(box.minX) && std::isfinite(box.minY) && std::isfinite(box.maxX) &&
             std::isfinite(box.maxY) && box.minX <= box.maxX && box.minY <= box.maxY,
         what);
}

/// Loads a map world both ways a user can (unknown cells as obstacles or free) and checks
/// what an accepted map promises (the messages name the harness's reader).
inline void loadMapBothWays(const std::string& yamlPath, const char* finiteVertices,
                            const char* finiteExtent) {
  for (bool unknownIsObstacle : {true, false}) {
    expectRefusalOrSuccess([&] {
      WorldOptions options;
      options.unknownIsObstacle = unknownIsObstacle;
      const World w = loadWorld(yamlPath, options);
      expectFinite(w.obstacles, finiteVertices);
      expectFinite(w.extent, finiteExtent);
    });
  }
}

}  // namespace dmg::fuzz
