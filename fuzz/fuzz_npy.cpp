// libFuzzer harness: NumPy .npy files (src/io/npy.cpp), as `dmg convolve` reads them.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "dmg/io/npy.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dmg::fuzz;
  const std::string path = ScratchDir::get().write("input.npy", data, size);
  expectRefusalOrSuccess([&] {
    const dmg::NpyArray a = dmg::readNpy(path);
    std::size_t count = 1;
    for (std::size_t d : a.shape) count *= d;
    expect(count == a.values.size(), "readNpy: shape matches the values");
    for (double v : a.values) expect(std::isfinite(v), "readNpy: values are finite");
  });
  // The Field reader adds the rank and grid checks on top of readNpy.
  expectRefusalOrSuccess([&] {
    const dmg::Field<float> f = dmg::readFieldNpy<float>(path, 0.1);
    expect(f.size() == f.spec().size(), "readFieldNpy: field matches its grid");
  });
  return 0;
}
