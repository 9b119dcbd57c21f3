// The grid file (format in cspace.hpp and docs/formats.md#dmgc): written by the output rule
// (core/detail/output_file.hpp: a unique temporary renamed over the path, never a foreign
// file), read by memory-mapping and checked completely before a grid is handed out.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/detail/hash.hpp"
#include "core/detail/input_file.hpp"
#include "core/detail/output_file.hpp"
#include "cspace/detail/cspace_storage.hpp"

namespace dmg {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the grid file is little-endian");

constexpr char kMagic[16] = {'D', 'M', 'G', 'C', 'S', 'P', 'A', 'C', 'E', 0, 0, 0, 0, 0, 0, 0};
constexpr std::size_t kHeaderBytes = 512;
constexpr std::size_t kHeaderChecksumAt = kHeaderBytes - 8;
constexpr std::size_t kAlignment = 4096;  // sections start on page boundaries (mmap-friendly)

std::size_t alignUp(std::size_t n) { return (n + kAlignment - 1) / kAlignment * kAlignment; }

struct Sections {
  std::uint64_t classOffset = 0, classBytes = 0, overlapOffset = 0, overlapBytes = 0;
  std::uint64_t dataChecksum = 0;
};

/// Fields in file order; the same code writes and reads them, so the layout has one source.
template <class Io>
void fields(Io& io, GridSpec& spec, CspaceBuildInfo& info, Sections& s) {
  io.i32(spec.nx);
  io.i32(spec.ny);
  io.i32(spec.orientations);
  std::int32_t reserved = 0;
  io.i32(reserved);
  io.f64(spec.cell);
  io.f64(spec.originX);
  io.f64(spec.originY);
  std::uint32_t method = static_cast<std::uint32_t>(info.method);
  io.u32(method);
  info.method = static_cast<OverlapMethod>(method);
  io.i32(info.nphi);
  io.f64(info.rimValue);
  io.f64(info.rimScale);
  io.f64(info.displacement);
  io.f64(info.margin);
  io.f64(info.dilation);
  io.f64(info.robotMaxRadius);
  io.f64(info.robotArea);
  io.u64(info.worldDigest);
  io.u64(info.robotDigest);
  io.f64(info.stateBounds.minX);
  io.f64(info.stateBounds.minY);
  io.f64(info.stateBounds.maxX);
  io.f64(info.stateBounds.maxY);
  io.u64(s.classOffset);
  io.u64(s.classBytes);
  io.u64(s.overlapOffset);
  io.u64(s.overlapBytes);
  io.u64(s.dataChecksum);
}

struct HeaderWriter {
  unsigned char* p;
  std::size_t at = 24;  // after magic, version and header size
  template <class T>
  void put(const T& v) {
    std::memcpy(p + at, &v, sizeof v);
    at += sizeof v;
  }
  void i32(std::int32_t& v) { put(v); }
  void u32(std::uint32_t& v) { put(v); }
  void u64(std::uint64_t& v) { put(v); }
  void f64(double& v) { put(v); }
};

struct HeaderReader {
  const unsigned char* p;
  std::size_t at = 24;
  template <class T>
  void get(T& v) {
    std::memcpy(&v, p + at, sizeof v);
    at += sizeof v;
  }
  void i32(std::int32_t& v) { get(v); }
  void u32(std::uint32_t& v) { get(v); }
  void u64(std::uint64_t& v) { get(v); }
  void f64(double& v) { get(v); }
};

std::uint64_t dataChecksum(const unsigned char* classes, std::size_t classBytes,
                           const unsigned char* overlap, std::size_t overlapBytes) {
  detail::Hasher64 h;
  h.update(classes, classBytes);
  if (overlapBytes) h.update(overlap, overlapBytes);
  return h.digest();
}

std::uint64_t headerChecksum(const unsigned char* header) {
  detail::Hasher64 h;
  h.update(header, kHeaderChecksumAt);
  return h.digest();
}

/// True when [offset, offset + bytes) lies inside a file of `size` bytes, decided without
/// forming the sum (which a crafted header can make wrap).
bool sectionInFile(std::uint64_t offset, std::uint64_t bytes, std::uint64_t size) {
  return offset <= size && bytes <= size - offset;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error("grid file '" + path + "': " + why);
}

/// The build record's numbers are what a build could have written: finite, margins and sizes
/// non-negative, rim factors >= 1, the state box non-empty (the header checksum only proves
/// the writer meant them).
void checkBuildInfo(const std::string& path, const CspaceBuildInfo& info) {
  const std::pair<const char*, double> distances[] = {{"displacement", info.displacement},
                                                      {"margin", info.margin},
                                                      {"dilation", info.dilation},
                                                      {"robot radius", info.robotMaxRadius},
                                                      {"robot area", info.robotArea}};
  for (const auto& [name, v] : distances)
    if (!(std::isfinite(v) && v >= 0))
      refuse(path, std::string("build info '") + name + "': expected a finite value >= 0");
  if (!(std::isfinite(info.rimValue) && info.rimValue >= 1 && std::isfinite(info.rimScale) &&
        info.rimScale >= 1))
    refuse(path, "build info 'rim': expected finite factors >= 1");
  if (info.nphi < 0) refuse(path, "build info 'nphi': expected >= 0");
  const Box2& b = info.stateBounds;
  if (!(std::isfinite(b.minX) && std::isfinite(b.minY) && std::isfinite(b.maxX) &&
        std::isfinite(b.maxY) && b.minX < b.maxX && b.minY < b.maxY))
    refuse(path, "build info 'state bounds': expected finite min < max on both axes");
}

/// dataChecksum() of a loaded grid, checking on the way that the data holds what a build
/// writes: 2-bit codes 0..2 (code 3 is OutOfBounds, never stored) and overlap values c in
/// [0, 1]. A file with recomputed checksums can hold anything else, and a NaN overlap would
/// reach `dmg query`'s output. Each block is checked while the hash has it in cache, by a
/// branch-free (vectorized) reduction, and searched for the culprit only when it fails:
/// measured on a 1.5 GB grid, +5% load time (a separate scalar pass cost +35%).
std::uint64_t checkedDataChecksum(const std::string& path, const OverlapGrid::Storage& g,
                                  std::size_t samples) {
  constexpr std::size_t kBlock = 1 << 14;  // bytes of classes, floats of overlap
  detail::Hasher64 h;
  for (std::size_t b = 0; b < g.classBytes; b += kBlock) {
    const std::size_t end = std::min(g.classBytes, b + kBlock);
    h.update(g.classes + b, end - b);
    const std::uint8_t* codes = g.classes;
    unsigned threes = 0;
    for (std::size_t i = b; i < end; ++i) threes |= codes[i] & (codes[i] >> 1) & 0x55u;
    if (!threes) continue;
    for (std::size_t i = b; i < end; ++i)
      if (g.classes[i] & (g.classes[i] >> 1) & 0x55u)
        refuse(path, "class section: code 3 in byte " + std::to_string(i) +
                         "; expected free, band or collision (codes 0, 1, 2)");
  }
  if (!g.overlap) return h.digest();
  for (std::size_t b = 0; b < samples; b += kBlock) {
    const std::size_t end = std::min(samples, b + kBlock);
    h.update(g.overlap + b, (end - b) * sizeof(float));
    const float* c = g.overlap;
    unsigned outside = 0;  // !(c >= 0) also catches NaN
    for (std::size_t i = b; i < end; ++i)
      outside |= static_cast<unsigned>(!(c[i] >= 0.0f)) | static_cast<unsigned>(c[i] > 1.0f);
    if (!outside) continue;
    for (std::size_t i = b; i < end; ++i)
      if (!(g.overlap[i] >= 0 && g.overlap[i] <= 1))
        refuse(path, "overlap section: sample " + std::to_string(i) + " holds " +
                         std::to_string(g.overlap[i]) + "; expected an overlap c in [0, 1]");
  }
  return h.digest();
}

}  // namespace

void saveOverlapGrid(const std::string& path, const OverlapGrid& grid) {
  GridSpec spec = grid.spec();
  CspaceBuildInfo info = grid.info();
  Sections s;
  s.classOffset = kAlignment;
  s.classBytes = grid.classBytes();
  s.overlapBytes = grid.hasOverlap() ? spec.size() * sizeof(float) : 0;
  s.overlapOffset = s.overlapBytes ? alignUp(s.classOffset + s.classBytes) : 0;
  const auto* overlap = reinterpret_cast<const unsigned char*>(grid.overlapData());
  s.dataChecksum = dataChecksum(grid.classData(), s.classBytes, overlap, s.overlapBytes);

  std::vector<unsigned char> header(kAlignment, 0);
  std::memcpy(header.data(), kMagic, sizeof kMagic);
  const std::uint32_t version = kGridFileVersion, headerSize = kHeaderBytes;
  std::memcpy(header.data() + 16, &version, 4);
  std::memcpy(header.data() + 20, &headerSize, 4);
  HeaderWriter w{header.data()};
  fields(w, spec, info, s);
  const std::uint64_t hc = headerChecksum(header.data());
  std::memcpy(header.data() + kHeaderChecksumAt, &hc, 8);

  detail::writeOutput(path, detail::OutputKind::Grid, "grid file", [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(header.data()),
              static_cast<std::streamsize>(header.size()));
    out.write(reinterpret_cast<const char*>(grid.classData()),
              static_cast<std::streamsize>(s.classBytes));
    if (s.overlapBytes) {
      const std::vector<char> gap(s.overlapOffset - (s.classOffset + s.classBytes), 0);
      out.write(gap.data(), static_cast<std::streamsize>(gap.size()));
      out.write(reinterpret_cast<const char*>(overlap),
                static_cast<std::streamsize>(s.overlapBytes));
    }
  });
}

OverlapGrid loadOverlapGrid(const std::string& path, const ExpectedInputs& expected) {
  // The input rule (core/detail/input_file.hpp): a FIFO or a folder given as a grid is
  // refused as "not a regular file" at once, never blocked on or mapped.
  void* map = nullptr;
  std::size_t size = 0;
  try {
    const detail::InputFile file(path, "dmg grid file (.dmgc)");
    size = static_cast<std::size_t>(file.size());
    if (size < kHeaderBytes)
      refuse(path, "truncated: " + std::to_string(size) + " bytes, a grid file has a " +
                       std::to_string(kHeaderBytes) + "-byte header");
    map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, file.fd(), 0);  // outlives the descriptor
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind("grid file '", 0) == 0) throw;
    refuse(path, what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  }
  if (map == MAP_FAILED) refuse(path, std::string("cannot map: ") + std::strerror(errno));
  auto storage = std::make_shared<OverlapGrid::Storage>();
  storage->map = map;  // unmapped by the storage on every exit, thrown or not
  storage->mapBytes = size;
  const auto* bytes = static_cast<const unsigned char*>(map);

  if (std::memcmp(bytes, kMagic, sizeof kMagic) != 0)
    refuse(path, "not a dmg grid file (wrong magic)");
  std::uint32_t version = 0, headerSize = 0;
  std::memcpy(&version, bytes + 16, 4);
  std::memcpy(&headerSize, bytes + 20, 4);
  if (version != kGridFileVersion)
    refuse(path, "format version " + std::to_string(version) + ", this build reads version " +
                     std::to_string(kGridFileVersion) + "; rebuild the grid with `dmg cspace`");
  if (headerSize != kHeaderBytes)
    refuse(path, "header size " + std::to_string(headerSize) + ", expected 512");
  std::uint64_t storedHeaderChecksum = 0;
  std::memcpy(&storedHeaderChecksum, bytes + kHeaderChecksumAt, 8);
  if (storedHeaderChecksum != headerChecksum(bytes))
    refuse(path, "header checksum mismatch (corrupted)");

  Sections s;
  HeaderReader r{bytes};
  fields(r, storage->spec, storage->info, s);
  // The writer's limit (kMaxGridSamples, cspace.hpp), named, before the spec's own checks.
  const GridSpec& claimed = storage->spec;
  const double claimedSamples = static_cast<double>(claimed.nx) * claimed.ny * claimed.orientations;
  if (claimed.nx > 0 && claimed.ny > 0 && claimed.orientations > 0 &&
      claimedSamples > static_cast<double>(kMaxGridSamples))
    refuse(path, "grid spec: " + std::to_string(claimed.nx) + " x " + std::to_string(claimed.ny) +
                     " x " + std::to_string(claimed.orientations) + " samples, more than the " +
                     std::to_string(kMaxGridSamples) +
                     " (kMaxGridSamples, 2^31 - 1) a grid file may hold");
  try {
    storage->spec.validate();
  } catch (const std::exception& e) {
    refuse(path, std::string("grid spec: ") + e.what());
  }
  if (static_cast<std::uint32_t>(storage->info.method) > 2) refuse(path, "unknown method code");
  checkBuildInfo(path, storage->info);
  const std::size_t samples = storage->spec.size();
  if (s.classBytes != packedClassBytes(samples))
    refuse(path, "class section of " + std::to_string(s.classBytes) + " bytes, the grid " +
                     storage->spec.describe() + " needs " +
                     std::to_string(packedClassBytes(samples)));
  if (s.overlapBytes != 0 && s.overlapBytes != samples * sizeof(float))
    refuse(path, "overlap section of " + std::to_string(s.overlapBytes) + " bytes, expected " +
                     std::to_string(samples * sizeof(float)) + " or none");
  // Offsets and sizes come from the file: every check below is written so that no sum can
  // wrap (a crafted header whose offsets add up past 2^64 must not pass), and no pointer is
  // formed before its section is known to lie inside the mapping.
  if (s.classOffset < kHeaderBytes || s.classOffset % kAlignment)
    refuse(path, "class section offset " + std::to_string(s.classOffset) +
                     ": expected a multiple of " + std::to_string(kAlignment) +
                     " after the header");
  if (!sectionInFile(s.classOffset, s.classBytes, size))
    refuse(path, "truncated or corrupt: the header puts the class section at " +
                     std::to_string(s.classOffset) + " + " + std::to_string(s.classBytes) +
                     " bytes, beyond the file's " + std::to_string(size) + " bytes");
  const std::uint64_t classEnd = s.classOffset + s.classBytes;  // <= size: cannot wrap
  if (s.overlapBytes) {
    if (s.overlapOffset < classEnd || s.overlapOffset % kAlignment)
      refuse(path, "overlap section offset " + std::to_string(s.overlapOffset) +
                       ": expected a multiple of " + std::to_string(kAlignment) +
                       " after the class section (which ends at " + std::to_string(classEnd) + ")");
    if (!sectionInFile(s.overlapOffset, s.overlapBytes, size))
      refuse(path, "truncated or corrupt: the header puts the overlap section at " +
                       std::to_string(s.overlapOffset) + " + " + std::to_string(s.overlapBytes) +
                       " bytes, beyond the file's " + std::to_string(size) + " bytes");
  }
  const std::uint64_t end = s.overlapBytes ? s.overlapOffset + s.overlapBytes : classEnd;
  if (end != size)
    refuse(path, "trailing data: " + std::to_string(size) + " bytes, the header describes " +
                     std::to_string(end));
  storage->classes = bytes + s.classOffset;
  storage->classBytes = s.classBytes;
  storage->overlap =
      s.overlapBytes ? reinterpret_cast<const float*>(bytes + s.overlapOffset) : nullptr;
  if (checkedDataChecksum(path, *storage, samples) != s.dataChecksum)
    refuse(path, "data checksum mismatch (corrupted)");
  if (expected.check) {
    if (storage->info.worldDigest != expected.worldDigest)
      refuse(path, "built for another map (world digest differs); rebuild it for this map");
    if (storage->info.robotDigest != expected.robotDigest)
      refuse(path, "built for another robot (robot digest differs); rebuild it for this robot");
  }
  summarizeClasses(*storage);
  return OverlapGrid(std::move(storage));
}

}  // namespace dmg
