// The tail-density cache file: format and rules in tail_cache.hpp.
#include "arm/detail/tail_cache.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/detail/hash.hpp"
#include "core/detail/input_file.hpp"
#include "core/detail/output_file.hpp"

namespace dmg::detail {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the tail cache is little-endian");

constexpr char kMagic[16] = {'D', 'M', 'G', 'T', 'A', 'I', 'L', 'S', 0, 0, 0, 0, 0, 0, 0, 0};
constexpr std::size_t kFixedBytes = 32;
constexpr std::size_t kRecordBytes = 64;
// More tails than this is not an arm we could enumerate; it guards the header size read
// from a corrupt file before its checksum can be checked.
constexpr std::uint32_t kMaxTails = 4096;

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error("tail cache '" + path + "': " + why);
}

template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof v);
}

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

std::uint64_t checksum(const void* data, std::size_t bytes) {
  Hasher64 h;
  h.update(data, bytes);
  return h.digest();
}

std::size_t headerBytes(std::size_t tails) { return kFixedBytes + kRecordBytes * tails + 8; }

}  // namespace

std::uint64_t tailCacheDigest(const Arm& arm, const std::vector<GridSpec>& grids,
                              std::uint64_t method) {
  Hasher64 h;
  h.value(kTailCacheVersion);
  h.value(method);
  h.value(static_cast<std::uint64_t>(arm.segments.size()));
  for (const ArmSegment& s : arm.segments) {
    h.value(static_cast<int>(s.type()));
    h.value(s.modules());
    h.value(s.statesPerModule());
    h.value(s.lMin());
    h.value(s.lMax());
    h.value(s.s());
    h.value(static_cast<std::uint64_t>(s.links().size()));
    for (double l : s.links()) h.value(l);
  }
  for (const GridSpec& g : grids) {
    h.value(g.nx);
    h.value(g.ny);
    h.value(g.orientations);
    h.value(g.cell);
    h.value(g.originX);
    h.value(g.originY);
  }
  return h.digest();
}

void saveTailCache(const std::string& path, std::uint64_t digest,
                   const std::vector<Field<float>>& tails) {
  std::vector<unsigned char> header(kMagic, kMagic + sizeof kMagic);
  put(header, kTailCacheVersion);
  put(header, static_cast<std::uint32_t>(tails.size()));
  put(header, digest);
  for (const Field<float>& f : tails) {
    const GridSpec& g = f.spec();
    put(header, static_cast<std::int32_t>(g.nx));
    put(header, static_cast<std::int32_t>(g.ny));
    put(header, static_cast<std::int32_t>(g.orientations));
    put(header, std::int32_t{0});
    put(header, g.cell);
    put(header, g.originX);
    put(header, g.originY);
    const std::uint64_t bytes = f.size() * sizeof(float);
    put(header, bytes);
    put(header, checksum(f.data(), bytes));
    put(header, std::uint64_t{0});  // reserved
  }
  put(header, checksum(header.data(), header.size()));

  detail::writeOutput(path, detail::OutputKind::TailCache, "tail cache", [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(header.data()),
              static_cast<std::streamsize>(header.size()));
    for (const Field<float>& f : tails)
      out.write(reinterpret_cast<const char*>(f.data()),
                static_cast<std::streamsize>(f.size() * sizeof(float)));
  });
}

std::vector<Field<float>> loadTailCache(const std::string& path, std::uint64_t digest,
                                        const std::vector<GridSpec>& expected) {
  // Only a regular file, opened without blocking on a FIFO (core/detail/input_file.hpp). At
  // most the bytes a cache of the expected grids (or the largest header) holds are read, so a
  // foreign file there cannot make us allocate without bound; `size` stays the file's, for
  // the checks and messages below.
  detail::InputFile file(path, "tail cache");
  const std::size_t size = static_cast<std::size_t>(file.size());
  std::uint64_t largest = headerBytes(expected.size());
  for (const GridSpec& g : expected) largest += g.size() * sizeof(float);
  const std::size_t wanted = static_cast<std::size_t>(
      std::min<std::uint64_t>(size, std::max<std::uint64_t>(largest, headerBytes(kMaxTails))));
  std::vector<unsigned char> bytes(wanted);
  if (file.read(bytes.data(), wanted) != wanted)
    refuse(path, "truncated while read (the file changed)");
  if (size < kFixedBytes + 8)
    refuse(path, "truncated: " + std::to_string(size) + " bytes, shorter than any header");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    refuse(path, "not a dmg tail cache (wrong magic)");
  const auto version = get<std::uint32_t>(bytes.data() + 16);
  if (version != kTailCacheVersion)
    refuse(path, "format version " + std::to_string(version) + ", this build reads version " +
                     std::to_string(kTailCacheVersion));
  const auto count = get<std::uint32_t>(bytes.data() + 20);
  if (count > kMaxTails)
    refuse(path, "implausible tail count " + std::to_string(count) + " (corrupted)");
  const std::size_t hb = headerBytes(count);
  if (size < hb)
    refuse(path, "truncated: " + std::to_string(size) + " bytes, the header alone needs " +
                     std::to_string(hb));
  if (get<std::uint64_t>(bytes.data() + hb - 8) != checksum(bytes.data(), hb - 8))
    refuse(path, "header checksum mismatch (corrupted)");
  // The checksum holds, so what follows is what some build wrote: now check it is ours.
  if (get<std::uint64_t>(bytes.data() + 24) != digest || count != expected.size())
    refuse(path, "built for another arm or grid (input digest differs); stale");

  std::vector<Field<float>> tails;
  std::size_t at = hb;
  for (std::uint32_t t = 0; t < count; ++t) {
    const unsigned char* r = bytes.data() + kFixedBytes + kRecordBytes * t;
    GridSpec g;
    g.nx = get<std::int32_t>(r);
    g.ny = get<std::int32_t>(r + 4);
    g.orientations = get<std::int32_t>(r + 8);
    g.cell = get<double>(r + 16);
    g.originX = get<double>(r + 24);
    g.originY = get<double>(r + 32);
    const auto dataBytes = get<std::uint64_t>(r + 40);
    const auto dataChecksum = get<std::uint64_t>(r + 48);
    if (g != expected[t])
      refuse(path, "tail " + std::to_string(t) + " is on grid " + g.describe() + ", expected " +
                       expected[t].describe() + "; stale");
    if (dataBytes != g.size() * sizeof(float))
      refuse(path, "tail " + std::to_string(t) + " holds " + std::to_string(dataBytes) +
                       " bytes, its grid needs " + std::to_string(g.size() * sizeof(float)));
    if (size - at < dataBytes)
      refuse(path, "truncated: " + std::to_string(size) + " bytes, the header describes more");
    if (checksum(bytes.data() + at, dataBytes) != dataChecksum)
      refuse(path, "data checksum of tail " + std::to_string(t) + " mismatch (corrupted)");
    std::vector<float> values(g.size());
    std::memcpy(values.data(), bytes.data() + at, dataBytes);
    tails.emplace_back(g, std::move(values));
    at += dataBytes;
  }
  if (at != size)
    refuse(path, "trailing data: " + std::to_string(size) + " bytes, the header describes " +
                     std::to_string(at));
  return tails;
}

}  // namespace dmg::detail
