// OverlapGrid lookups and the small shared definitions of cspace.hpp.
#include <sys/mman.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/detail/parallel.hpp"
#include "cspace/detail/cspace_storage.hpp"
#include "dmg/core/nearest_orientation.hpp"

namespace dmg {

const char* toString(CellClass c) {
  switch (c) {
    case CellClass::Free: return "free";
    case CellClass::Band: return "band";
    case CellClass::Collision: return "collision";
    case CellClass::OutOfBounds: return "out_of_bounds";
  }
  return "?";
}

const char* toString(OverlapMethod m) {
  switch (m) {
    case OverlapMethod::Dmg: return "dmg";
    case OverlapMethod::Rotate: return "rotate";
    case OverlapMethod::Direct: return "direct";
  }
  return "?";
}

OverlapMethod parseOverlapMethod(const std::string& name) {
  if (name == "dmg") return OverlapMethod::Dmg;
  if (name == "rotate") return OverlapMethod::Rotate;
  if (name == "direct") return OverlapMethod::Direct;
  throw std::invalid_argument("method '" + name + "': expected dmg, rotate or direct");
}

GridSpec cspaceGrid(const Box2& bounds, const CspaceOptions& options) {
  if (bounds.empty() || !std::isfinite(bounds.minX) || !std::isfinite(bounds.maxX) ||
      !std::isfinite(bounds.minY) || !std::isfinite(bounds.maxY) || bounds.maxX <= bounds.minX ||
      bounds.maxY <= bounds.minY)
    throw std::invalid_argument("state bounds: expected finite min < max on both axes");
  const double longer = std::max(bounds.maxX - bounds.minX, bounds.maxY - bounds.minY);
  if (options.cell == 0 && options.cellsPerSide < 1)
    throw std::invalid_argument("option 'cellsPerSide': expected >= 1 (with cell 0)");
  const double h = options.cell == 0 ? longer / options.cellsPerSide : options.cell;
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("option 'cell': expected a finite cell size > 0 (metres)");
  if (options.orientations < 1 || options.orientations > 4096)
    throw std::invalid_argument("option 'orientations': expected 1..4096");
  const double cellsX = std::ceil((bounds.maxX - bounds.minX) / h - 1e-9);
  const double cellsY = std::ceil((bounds.maxY - bounds.minY) / h - 1e-9);
  const double samples = cellsX * cellsY * options.orientations;
  if (samples > static_cast<double>(kMaxGridSamples) || cellsX > 1 << 20 || cellsY > 1 << 20) {
    const auto count = [](double n) {  // a count past a double's range says so, not "inf"
      char c[32];
      std::snprintf(c, sizeof c, std::isfinite(n) ? "%.6g" : "more than 1e308", n);
      return std::string(c);
    };
    char text[200];  // %.17g: a cell of 1e-300 m is not "0.000000 m"
    std::snprintf(text, sizeof text,
                  "a cell of %.17g m gives %s x %s cells x %d orientations = %s samples", h,
                  count(cellsX).c_str(), count(cellsY).c_str(), options.orientations,
                  count(samples).c_str());
    throw std::invalid_argument(
        std::string("option 'cell': ") + text + "; expected at most " +
        std::to_string(kMaxGridSamples) +
        " samples (2^31 - 1, the grid file's "
        "limit, kMaxGridSamples) and 2^20 cells a side: choose a larger cell "
        "or fewer orientations");
  }
  GridSpec g;
  g.nx = std::max(1, static_cast<int>(cellsX));
  g.ny = std::max(1, static_cast<int>(cellsY));
  g.orientations = options.orientations;
  g.cell = h;
  g.originX = bounds.minX + h / 2;
  g.originY = bounds.minY + h / 2;
  return g;
}

double worstCaseDisplacement(const GridSpec& grid, double rMax) {
  return grid.cell * std::sqrt(0.5) + 2 * rMax * std::sin(kPi / (2.0 * grid.orientations));
}

OverlapGrid::Storage::~Storage() {
  if (map) munmap(map, mapBytes);
}

OverlapGrid::OverlapGrid() = default;
OverlapGrid::~OverlapGrid() = default;
OverlapGrid::OverlapGrid(OverlapGrid&&) noexcept = default;
OverlapGrid& OverlapGrid::operator=(OverlapGrid&&) noexcept = default;
OverlapGrid::OverlapGrid(std::shared_ptr<const Storage> storage) : storage_(std::move(storage)) {}

const GridSpec& OverlapGrid::spec() const { return storage_->spec; }
const CspaceBuildInfo& OverlapGrid::info() const { return storage_->info; }
bool OverlapGrid::hasOverlap() const { return storage_ && storage_->overlap; }
const float* OverlapGrid::overlapData() const { return storage_->overlap; }
const std::uint8_t* OverlapGrid::classData() const { return storage_->classes; }
std::size_t OverlapGrid::classBytes() const { return storage_->classBytes; }

namespace {

unsigned packedCode(const std::uint8_t* packed, std::size_t i) {
  return (packed[i / 4] >> (2 * (i % 4))) & 3u;
}

}  // namespace

namespace {

/// The summary with blocks of 2^shift samples of a grid of nx × ny × nt whose (finer) codes
/// `code(ix, iy, j)` gives; shift is relative to those codes' indices, along x shiftX of them.
template <class Code>
ClassSummary summarize(int nx, int ny, int nt, int shiftX, int shift, const Code& code) {
  ClassSummary sum;
  sum.shift = shift;
  sum.bx = ((nx - 1) >> shiftX) + 1;
  sum.by = ((ny - 1) >> shift) + 1;
  sum.bt = ((nt - 1) >> shift) + 1;
  const std::size_t blocksPerSlab = static_cast<std::size_t>(sum.bx) * sum.by;
  std::vector<std::uint8_t> codes(blocksPerSlab * sum.bt);
  constexpr std::uint8_t kUnset = 0xff, kMixed = static_cast<std::uint8_t>(CellClass::Band);
  // One slab of blocks (2^shift orientations) per task: tasks write disjoint ranges.
  detail::parallelFor(sum.bt, [&](long begin, long end) {
    for (long t = begin; t < end; ++t) {
      std::uint8_t* slab = codes.data() + blocksPerSlab * t;
      std::fill(slab, slab + blocksPerSlab, kUnset);
      const int j1 = std::min<int>(nt, static_cast<int>((t + 1) << shift));
      for (int j = static_cast<int>(t << shift); j < j1; ++j)
        for (int iy = 0; iy < ny; ++iy) {
          std::uint8_t* row = slab + static_cast<std::size_t>(iy >> shift) * sum.bx;
          for (int ix = 0; ix < nx; ++ix) {
            const auto c = static_cast<std::uint8_t>(code(ix, iy, j));
            std::uint8_t& b = row[ix >> shiftX];
            b = b == kUnset || b == c ? c : kMixed;
          }
        }
    }
  });
  sum.codes.assign(packedClassBytes(codes.size()), 0);
  for (std::size_t b = 0; b < codes.size(); ++b)
    sum.codes[b / 4] = static_cast<std::uint8_t>(sum.codes[b / 4] | (codes[b] << (2 * (b % 4))));
  return sum;
}

}  // namespace

void summarizeClasses(OverlapGrid::Storage& storage) {
  const GridSpec& g = storage.spec;
  const std::uint8_t* classes = storage.classes;
  ClassSummary fine;
  if (g.nx % 4 == 0) {
    // Each byte is the 4 samples of one block row (rows start on bytes): a block is Free
    // when its bytes are all 0x00, Collision when all 0xAA (4 × code 2), Band otherwise —
    // a quarter of the work per sample, on a grid of 10^8 samples and more.
    fine = summarize(g.nx / 4, g.ny, g.orientations, 0, 2, [&](int bx, int iy, int j) {
      const std::uint8_t byte = classes[g.index(4 * bx, iy, j) / 4];
      return byte == 0x00 ? CellClass::Free : byte == 0xAA ? CellClass::Collision : CellClass::Band;
    });
  } else {
    fine = summarize(g.nx, g.ny, g.orientations, 2, 2, [&](int ix, int iy, int j) {
      return packedCode(classes, g.index(ix, iy, j));
    });
  }
  ClassSummary coarse = summarize(fine.bx, fine.by, fine.bt, 2, 2, [&](int bx, int by, int bt) {
    return fine.code(bx << 2, by << 2, bt << 2);
  });
  coarse.shift = 4;  // in sample indices
  storage.summaries = {std::move(coarse), std::move(fine)};
}

CellClass OverlapGrid::classAt(int ix, int iy, int j) const {
  const Storage& st = *storage_;
  for (const ClassSummary& level : st.summaries) {
    const unsigned code = level.code(ix, iy, j);
    if (code != static_cast<unsigned>(CellClass::Band)) return static_cast<CellClass>(code);
  }
  return static_cast<CellClass>(packedCode(st.classes, st.spec.index(ix, iy, j)));
}

CellClass OverlapGrid::nearestSample(double x, double y, double theta, int& ix, int& iy,
                                     int& j) const {
  const GridSpec& g = storage_->spec;
  // containsXY()'s test, on the same quotients that give the nearest sample (the argument of
  // cspace.hpp bounds the displacement to it).
  const double fx = (x - g.originX) / g.cell + 0.5, fy = (y - g.originY) / g.cell + 0.5;
  if (!(fx >= 0 && fy >= 0 && fx <= g.nx && fy <= g.ny) || !std::isfinite(theta))
    return CellClass::OutOfBounds;
  ix = std::min(g.nx - 1, static_cast<int>(fx));
  iy = std::min(g.ny - 1, static_cast<int>(fy));
  j = nearestOrientation(g, theta);  // the one rule, shared with dmg render's nearestSlice
  return classAt(ix, iy, j);
}

CellClass OverlapGrid::classify(double x, double y, double theta) const {
  int ix, iy, j;
  return nearestSample(x, y, theta, ix, iy, j);
}

float OverlapGrid::overlap(double x, double y, double theta) const {
  if (!hasOverlap())
    throw std::logic_error("OverlapGrid::overlap: this grid has no overlap values");
  const GridSpec& g = storage_->spec;
  if (!g.containsXY(x, y) || !std::isfinite(theta)) return 0.0f;
  const double fx = std::min(std::max((x - g.originX) / g.cell, 0.0), g.nx - 1.0);
  const double fy = std::min(std::max((y - g.originY) / g.cell, 0.0), g.ny - 1.0);
  double ft = std::fmod(theta / kTwoPi * g.orientations, g.orientations);
  if (ft < 0) ft += g.orientations;
  const int x0 = std::min(static_cast<int>(fx), std::max(g.nx - 2, 0));
  const int y0 = std::min(static_cast<int>(fy), std::max(g.ny - 2, 0));
  const int x1 = std::min(x0 + 1, g.nx - 1), y1 = std::min(y0 + 1, g.ny - 1);
  // ft + N may round to N itself for a tiny negative ft: the wrap takes it to slice 0.
  const int j0 = g.wrapOrientation(static_cast<long long>(ft)), j1 = g.wrapOrientation(j0 + 1);
  const double wx = fx - x0, wy = fy - y0, wt = ft - std::floor(ft);
  const float* c = storage_->overlap;
  auto at = [&](int ix, int iy, int j) { return static_cast<double>(c[g.index(ix, iy, j)]); };
  auto slice = [&](int j) {
    return (1 - wy) * ((1 - wx) * at(x0, y0, j) + wx * at(x1, y0, j)) +
           wy * ((1 - wx) * at(x0, y1, j) + wx * at(x1, y1, j));
  };
  return static_cast<float>((1 - wt) * slice(j0) + wt * slice(j1));
}

std::array<double, 3> OverlapGrid::classFractions() const {
  std::array<std::size_t, 4> counts{};
  const std::size_t n = storage_->spec.size();
  for (std::size_t i = 0; i < n; ++i) ++counts[packedCode(storage_->classes, i)];
  const double total = static_cast<double>(n);
  return {counts[0] / total, counts[1] / total, counts[2] / total};
}

}  // namespace dmg
