#include <gtest/gtest.h>

#include "support/npy_bytes.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "dmg/io/npy.hpp"

using dmg::Field;
using dmg::GridSpec;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + name; }

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <class T>
std::string littleEndian(const std::vector<T>& values) {
  std::string out;
  for (T v : values) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);  // the test hosts are little-endian (checked below)
    out.append(reinterpret_cast<const char*>(b), sizeof b);
  }
  return out;
}

/// The message of the std::runtime_error `f` throws; a test failure when it throws nothing.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::runtime_error";
  return "";
}

/// Writes `bytes` to `name`, reads it, and checks the error names the file and `expected`.
void expectRejected(const std::string& name, const std::string& bytes,
                    const std::string& expected) {
  const std::string path = tempPath(name);
  writeBytes(path, bytes);
  const std::string message = errorOf([&] { dmg::readNpy(path); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(expected), std::string::npos) << message;
}

const std::string kDict23 = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";

}  // namespace

GTEST_TEST(Npy, HostIsLittleEndian) {
  // Only the hand-made fixtures below assume this; the library does not.
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  ASSERT_EQ(first, 1) << "fixtures in this file assume a little-endian host";
}

GTEST_TEST(Npy, FloatFieldRoundTripIsBitExact) {
  Field<float> f(GridSpec::centered(5, 3, 4, 0.25));
  for (std::size_t i = 0; i < f.size(); ++i) f.values()[i] = std::sin(0.37f * i) * 1e-3f;
  f.values()[7] = std::numeric_limits<float>::denorm_min();
  f.values()[8] = -0.0f;
  const std::string path = tempPath("round_trip_f4.npy");
  dmg::writeFieldNpy(path, f);
  const std::string bytes = bytesOf(path);
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t headerLen =
      static_cast<unsigned char>(bytes[8]) + 256u * static_cast<unsigned char>(bytes[9]);
  EXPECT_EQ((10 + headerLen) % 64, 0u);
  EXPECT_EQ(bytes[10 + headerLen - 1], '\n');
  EXPECT_NE(bytes.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(bytes.find("'shape': (4, 3, 5)"), std::string::npos);

  const Field<float> g = dmg::readFieldNpy<float>(path, 0.25);
  EXPECT_EQ(g.spec(), f.spec());
  ASSERT_EQ(g.size(), f.size());
  EXPECT_EQ(std::memcmp(g.data(), f.data(), f.size() * sizeof(float)), 0);

  const dmg::NpyArray a = dmg::readNpy(path);
  EXPECT_EQ(a.dtype, dmg::NpyDtype::Float32);
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{4, 3, 5}));
}

GTEST_TEST(Npy, DoubleFieldRoundTripIsBitExact) {
  Field<double> f(GridSpec::centered(2, 7, 3, 1.5));
  for (std::size_t i = 0; i < f.size(); ++i) f.values()[i] = 1.0 / (i + 3.0) - 1e-300 * i;
  f.values()[0] = std::numeric_limits<double>::max();
  const std::string path = tempPath("round_trip_f8.npy");
  dmg::writeFieldNpy(path, f);
  const Field<double> g = dmg::readFieldNpy<double>(path, 1.5);
  EXPECT_EQ(g.spec(), f.spec());
  ASSERT_EQ(g.size(), f.size());
  EXPECT_EQ(std::memcmp(g.data(), f.data(), f.size() * sizeof(double)), 0);
  EXPECT_EQ(dmg::readNpy(path).dtype, dmg::NpyDtype::Float64);
}

GTEST_TEST(Npy, OneAndZeroDimensionalShapesRoundTrip) {
  const std::vector<double> five = {1, 2, 3, 4, 5};
  const std::string path = tempPath("vector.npy");
  dmg::writeNpy(path, {5}, five.data());
  EXPECT_NE(bytesOf(path).find("'shape': (5,)"), std::string::npos);
  dmg::NpyArray a = dmg::readNpy(path);
  EXPECT_EQ(a.shape, std::vector<std::size_t>{5});
  EXPECT_EQ(a.values, five);

  const float scalar = 2.5f;
  dmg::writeNpy(path, {}, &scalar);
  EXPECT_NE(bytesOf(path).find("'shape': ()"), std::string::npos);
  a = dmg::readNpy(path);
  EXPECT_TRUE(a.shape.empty());
  EXPECT_EQ(a.values, std::vector<double>{2.5});
}

GTEST_TEST(Npy, ReadsTheByteLayoutNumpyWrites) {
  // np.save(p, np.arange(6.0).reshape(2, 3) / 4)
  const std::string path = tempPath("numpy_layout.npy");
  const std::string file =
      dmg::test::npyV1(kDict23, littleEndian<double>({0, 0.25, 0.5, 0.75, 1, 1.25}));
  ASSERT_EQ(file.size(), 128u + 48u);
  writeBytes(path, file);
  const dmg::NpyArray a = dmg::readNpy(path);
  EXPECT_EQ(a.dtype, dmg::NpyDtype::Float64);
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(a.values, (std::vector<double>{0, 0.25, 0.5, 0.75, 1, 1.25}));

  // Rank 2 (ny, nx) is one orientation: f(ix, iy, 0) = a[iy, ix].
  const Field<float> f = dmg::readFieldNpy<float>(path, 0.5);
  EXPECT_EQ(f.spec(), GridSpec::centered(3, 2, 1, 0.5));
  EXPECT_EQ(f(2, 0, 0), 0.5f);
  EXPECT_EQ(f(0, 1, 0), 0.75f);
}

GTEST_TEST(Npy, AcceptsKeysInAnyOrderAndVersions2And3) {
  const std::string data = littleEndian<float>({1, 2});
  const std::string dict = "{'shape': (2,), 'fortran_order': False, 'descr': '<f4'}";
  const std::string path = tempPath("any_order.npy");
  writeBytes(path, dmg::test::npyV1(dict, data));
  EXPECT_EQ(dmg::readNpy(path).values, (std::vector<double>{1, 2}));

  for (char version : {'\x02', '\x03'}) {
    std::string header = dict;
    header.append(63 - (12 + header.size()) % 64, ' ');
    header += '\n';
    std::string file("\x93NUMPY", 6);
    file += version;
    file += '\0';
    for (int b = 0; b < 4; ++b) file += static_cast<char>((header.size() >> (8 * b)) & 0xFF);
    writeBytes(path, file + header + data);
    EXPECT_EQ(dmg::readNpy(path).values, (std::vector<double>{1, 2})) << int(version);
  }
}

GTEST_TEST(Npy, WritesVersion2WhenTheHeaderDoesNotFitVersion1) {
  // 30000 dimensions of 1 make a header longer than v1.0's 65535 bytes.
  const std::vector<std::size_t> shape(30000, 1);
  const double value = 3.0;
  const std::string path = tempPath("v2.npy");
  dmg::writeNpy(path, shape, &value);
  const std::string bytes = bytesOf(path);
  ASSERT_GE(bytes.size(), 12u);
  EXPECT_EQ(bytes[6], '\x02');
  const dmg::NpyArray a = dmg::readNpy(path);
  EXPECT_EQ(a.shape, shape);
  EXPECT_EQ(a.values, std::vector<double>{3.0});
}

GTEST_TEST(Npy, RejectsBadDtypesNamingThem) {
  const std::string data(48, '\0');
  expectRejected(
      "i8.npy",
      dmg::test::npyV1("{'descr': '<i8', 'fortran_order': False, 'shape': (2, 3), }", data),
      "expected dtype '<f4' or '<f8', got '<i8'");
  const std::string big = errorOf([&] {
    const std::string path = tempPath("big_endian.npy");
    writeBytes(path, dmg::test::npyV1("{'descr': '>f8', 'fortran_order': False, 'shape': (2, 3), }",
                                      data));
    dmg::readNpy(path);
  });
  EXPECT_NE(big.find("'>f8'"), std::string::npos) << big;
  EXPECT_NE(big.find("big-endian is not supported"), std::string::npos) << big;
  expectRejected(
      "native.npy",
      dmg::test::npyV1("{'descr': '=f8', 'fortran_order': False, 'shape': (2, 3), }", data),
      "got '=f8'");
  expectRejected(
      "structured.npy",
      dmg::test::npyV1("{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (6,), }", data),
      "descr");
}

GTEST_TEST(Npy, RejectsFortranOrder) {
  expectRejected("fortran.npy",
                 dmg::test::npyV1("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }",
                                  std::string(48, '\0')),
                 "fortran_order");
}

GTEST_TEST(Npy, RejectsBadMagicAndTruncation) {
  const std::string good = dmg::test::npyV1(kDict23, std::string(48, '\0'));
  expectRejected("empty.npy", "", "truncated");
  expectRejected("short.npy", good.substr(0, 7), "truncated");
  expectRejected("magic.npy", "PK\x03\x04" + good.substr(4), "magic");
  std::string v9 = good;
  v9[6] = '\x09';
  expectRejected("version.npy", v9, "version");
  expectRejected("header_cut.npy", good.substr(0, 40), "header");
  expectRejected("data_cut.npy", good.substr(0, good.size() - 1), "shape (2, 3)");
  expectRejected("data_long.npy", good + "x", "shape (2, 3)");
}

GTEST_TEST(Npy, RejectsHeadersThatDoNotParse) {
  const std::string d(48, '\0');
  expectRejected("no_brace.npy",
                 dmg::test::npyV1("'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)", d),
                 "'{'");
  expectRejected("no_shape.npy", dmg::test::npyV1("{'descr': '<f8', 'fortran_order': False, }", d),
                 "'shape'");
  expectRejected("no_descr.npy", dmg::test::npyV1("{'fortran_order': False, 'shape': (2, 3), }", d),
                 "'descr'");
  expectRejected(
      "extra_key.npy",
      dmg::test::npyV1("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), 'x': 1}", d),
      "'x'");
  expectRejected("bad_bool.npy",
                 dmg::test::npyV1("{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 3), }", d),
                 "fortran_order");
  expectRejected(
      "neg_dim.npy",
      dmg::test::npyV1("{'descr': '<f8', 'fortran_order': False, 'shape': (-2, 3), }", d),
      "'shape'");
  expectRejected("not_tuple.npy",
                 dmg::test::npyV1("{'descr': '<f8', 'fortran_order': False, 'shape': (6), }", d),
                 "'shape'");
  expectRejected("list.npy",
                 dmg::test::npyV1("{'descr': '<f8', 'fortran_order': False, 'shape': [2, 3], }", d),
                 "'('");
  expectRejected("unterminated.npy", dmg::test::npyV1("{'descr': '<f8, 'fortran_order': False}", d),
                 "header");
  expectRejected("trailing.npy", dmg::test::npyV1(kDict23 + " junk", d), "after the header");
  expectRejected(
      "huge_dim.npy",
      dmg::test::npyV1(
          "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,), }", d),
      "'shape'");
}

GTEST_TEST(Npy, RefusesHugeShapesBeforeAllocating) {
  // 10^15 elements claimed by a 200-byte file: refused from the file size, nothing allocated
  // (an attempted 8 PB allocation would throw std::bad_alloc, not runtime_error).
  const std::string dict =
      "{'descr': '<f8', 'fortran_order': False, 'shape': (100000, 100000, 100000), }";
  std::string file = dmg::test::npyV1(dict, "");
  file.append(200 - file.size(), '\0');
  ASSERT_EQ(file.size(), 200u);
  expectRejected("hostile.npy", file, "shape (100000, 100000, 100000)");
  // A product that overflows 64 bits.
  expectRejected(
      "overflow.npy",
      dmg::test::npyV1(
          "{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296), }", ""),
      "overflows");
  // Header length beyond the end of the file.
  std::string longHeader = dmg::test::npyV1(kDict23, "");
  longHeader[9] = '\x7f';
  expectRejected("long_header.npy", longHeader, "truncated");
}

GTEST_TEST(Npy, RejectsNonFiniteValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectRejected("nan.npy", dmg::test::npyV1(kDict23, littleEndian<double>({0, 1, nan, 3, 4, 5})),
                 "element 2 is nan");
  expectRejected(
      "inf.npy",
      dmg::test::npyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }",
                       littleEndian<float>({-std::numeric_limits<float>::infinity(), 0})),
      "element 0 is -inf");
  (void)inf;
}

GTEST_TEST(Npy, FieldReaderChecksRankAndDimensions) {
  const std::string path = tempPath("rank.npy");
  const std::vector<float> values(24, 1.0f);
  auto check = [&](const std::vector<std::size_t>& shape, const std::string& expected) {
    dmg::writeNpy(path, shape, values.data());
    const std::string message = errorOf([&] { dmg::readFieldNpy<float>(path, 1.0); });
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  };
  check({24}, "got (24,)");
  check({2, 3, 2, 2}, "got (2, 3, 2, 2)");
  check({}, "got ()");
  check({0, 3}, "shape (0, 3)");
  check({2, 0, 3}, "shape (2, 0, 3)");
  // Finite in double but not in float.
  const double big = 1e300;
  dmg::writeNpy(path, {1, 1}, &big);
  EXPECT_NO_THROW(dmg::readFieldNpy<double>(path, 1.0));
  EXPECT_NE(errorOf([&] { dmg::readFieldNpy<float>(path, 1.0); }).find("float"), std::string::npos);
}

GTEST_TEST(Npy, WriteErrorsNameThePath) {
  const float v = 1;
  const std::string path = "/nonexistent/dir/x.npy";
  const std::string message = errorOf([&] { dmg::writeNpy(path, {1}, &v); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(errorOf([&] { dmg::readNpy(path); }).find(path), std::string::npos);
}

GTEST_TEST(Npy, CorruptedFilesThrowRuntimeErrorAndNeverCrash) {
  // Every truncation and single-byte corruption of a valid file either reads or throws
  // std::runtime_error (anything else, e.g. bad_alloc or a crash, fails the test).
  const std::string good = dmg::test::npyV1(kDict23, littleEndian<double>({1, 2, 3, 4, 5, 6}));
  const std::string path = tempPath("corrupt.npy");
  auto readOrRuntimeError = [&](const std::string& bytes, const std::string& what) {
    writeBytes(path, bytes);
    try {
      dmg::readNpy(path);
    } catch (const std::runtime_error&) {
    } catch (...) {
      ADD_FAILURE() << what << " threw something other than std::runtime_error";
    }
  };
  for (std::size_t n = 0; n < good.size(); ++n)
    readOrRuntimeError(good.substr(0, n), "truncation to " + std::to_string(n));
  // The 128-byte preamble and header, where structure lives, and the first value (0xff in
  // its top byte makes it -inf).
  for (std::size_t i = 0; i < 136; ++i)
    for (const char c : {'\0', '\xff', '9', ','}) {
      std::string bad = good;
      bad[i] = c;
      readOrRuntimeError(bad, "byte " + std::to_string(i) + " set to " + std::to_string(c));
    }
}
