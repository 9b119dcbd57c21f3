// The union and its load-time check at scale: normalize() and checkUnion() timed apart on
// generated inputs whose union is known (tests/geometry/union_inputs.hpp): one circle polygon
// of n vertices, a subdivided square, a mesh-export style soup (duplicates, T-junctions,
// overlaps, slivers). Each result's area is compared with the known one; a wrong area fails.
//   bench_union [--quick]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "dmg/geometry/geometry.hpp"
#include "geometry/union_inputs.hpp"

namespace {

bool run(const char* name, const dmg::PolygonSet& pieces, double expectedArea) {
  std::size_t vertices = 0;
  for (const dmg::Polygon& p : pieces) vertices += p.outer.size();
  dmg::PolygonSet result;
  const double tUnion = dmg::bench::seconds([&] { result = dmg::normalize(pieces); });
  const double tCheck = dmg::bench::seconds([&] { dmg::checkUnion(pieces, result); });
  const double a = dmg::area(result);
  const bool ok = std::abs(a - expectedArea) <= 1e-9 * expectedArea;
  std::printf("%-28s %9zu pieces %9zu vertices  union %9s  check %9s  area %.12g%s\n", name,
              pieces.size(), vertices, dmg::bench::fmtTime(tUnion).c_str(),
              dmg::bench::fmtTime(tCheck).c_str(), a, ok ? "" : "  WRONG AREA");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && !std::strcmp(argv[1], "--quick");
  bool ok = true;
  const double pi = 3.14159265358979323846;
  for (const std::size_t n : quick ? std::vector<std::size_t>{20000}
                                   : std::vector<std::size_t>{20000, 40000, 100000, 1000000}) {
    const double area = 0.5 * n * 100.0 * std::sin(2 * pi / n);
    ok &= run(("circle " + std::to_string(n)).c_str(), {dmg::test::circleOf(n, 20, 20, 10)}, area);
  }
  for (const int k : quick ? std::vector<int>{50} : std::vector<int>{50, 100, 707}) {
    ok &= run(("square " + std::to_string(2 * k * k) + " tri").c_str(),
              dmg::test::subdividedSquare(k, 10), 100.0);
  }
  for (const int k : quick ? std::vector<int>{28} : std::vector<int>{28, 56, 400}) {
    ok &= run(("soup k=" + std::to_string(k)).c_str(), dmg::test::meshSoup(k, 10, 1), 100.0);
  }
  std::printf("peak RSS %.0f MB\n", dmg::bench::peakRssBytes() / 1e6);
  return ok ? 0 : 1;
}
