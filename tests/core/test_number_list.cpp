// The one parser of comma-separated number lists (dmg/core/number_list.hpp): what it reads,
// what it refuses and that every refusal names the option, the text and the item. The
// library's wrappers (parseArmStates, parseTolerance) are checked against it in
// tests/ompl/arm/test_arm_planning.cpp, the CLI's entry points in tests/cli/test_plan_arm_cli.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/core/number_list.hpp"

namespace dmg {
namespace {

/// The message of the std::invalid_argument `f` throws ("" and a failure when it throws none).
template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

const NumberList kThree{"--opt", "a,b,c", 3, {}};

TEST(NumberList, ReadsFiniteNumbersWithSpacesAroundThem) {
  EXPECT_EQ(parseNumberList("1,-2.5,3e2", kThree), (std::vector<double>{1, -2.5, 300}));
  EXPECT_EQ(parseNumberList(" 1 ,\t2, 3\t", kThree), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(parseNumberList("0x10,+1,-0", kThree), (std::vector<double>{16, 1, 0}));
  // Any count with count 0; a denormal underflow is still a finite number.
  EXPECT_EQ(parseNumberList("7", {"--n", "numbers"}).size(), 1u);
  EXPECT_EQ(parseNumberList("1,2,3,4,5", {"--n", "numbers"}).size(), 5u);
  EXPECT_TRUE(std::isfinite(parseNumberList("1e-320", {"--n", "numbers"})[0]));
}

TEST(NumberList, EveryRefusalNamesTheOptionTheFormTheTextAndTheItem) {
  const struct {
    const char* text;
    const char* why;
  } cases[] = {
      {"", "nothing"},
      {" ", "nothing"},
      {"1,,3", "item 2 is empty"},
      {"1, ,3", "item 2 is empty"},
      {",1,2", "item 1 is empty"},
      {"1,2,", "a trailing comma"},
      {"1,2,3,", "a trailing comma"},
      {"1,x,3", "item 2 'x' is not a number"},
      {"1,2 3,4", "item 2 '2 3' is not a number"},
      {"1,2,3x", "item 3 '3x' is not a number"},
      {"1,\n2,3", "item 2 '\n2' is not a number"},
      {"nan,2,3", "item 1 is not a finite number"},
      {"1,-inf,3", "item 2 is not a finite number"},
      {"1,2,1e999", "item 3 is not a finite number"},
      {"1,2,-1e999", "item 3 is not a finite number"},
      {"1,2", "2 numbers, not 3"},
      {"1,2,3,4", "4 numbers, not 3"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string("text '") + c.text + "'");
    EXPECT_EQ(messageOf([&] { parseNumberList(c.text, kThree); }),
              std::string("--opt: expected a,b,c, got '") + c.text + "': " + c.why);
  }
}

TEST(NumberList, FieldNamesAndTheMinimum) {
  EXPECT_EQ(messageOf([] { parsePose("1,2,nan", "--goal"); }),
            "--goal: expected x,y,theta (three finite numbers: m, m, rad), got '1,2,nan': theta is "
            "not a finite number");
  EXPECT_EQ(messageOf([] { parsePose("1,,0", "--goal"); }),
            "--goal: expected x,y,theta (three finite numbers: m, m, rad), got '1,,0': y is empty");
  EXPECT_EQ(messageOf([] { parsePoseTolerance("0.1,-0.5", "--tolerance"); }),
            "--tolerance: expected POS,ANG (two non-negative numbers: m, rad), got '0.1,-0.5': ANG "
            "is below 0");
  EXPECT_EQ(messageOf([] {
              parseNumberList("3,0.5", {"--rim", "V,k", 2, {}, 1});
            }),
            "--rim: expected V,k, got '3,0.5': item 2 is below 1");
  const PoseTolerance t = parsePoseTolerance("0,0.25", "--tolerance");
  EXPECT_EQ(t.position, 0);
  EXPECT_EQ(t.orientation, 0.25);
}

TEST(NumberList, APoseWrapsThetaIntoOmplsRange) {
  const double kPi = std::acos(-1.0);
  const Pose2 p = parsePose("1.5,-2, 7", "--goal");
  EXPECT_EQ(p.x, 1.5);
  EXPECT_EQ(p.y, -2);
  EXPECT_NEAR(p.theta, 7 - 2 * kPi, 1e-15);  // one turn off, within rounding of 2π
  EXPECT_EQ(parsePose("0,0,3.141592653589793", "--goal").theta, wrapAngleSo2(kPi));
}

TEST(IntegerList, TheSameRulesPlusIntegrality) {
  const NumberList states{"--start", "s0,s1,..."};
  EXPECT_EQ(parseIntegerList("0, 1,-7,3.0,2e1", states), (std::vector<int>{0, 1, -7, 3, 20}));
  EXPECT_EQ(parseIntegerList("2147483647,-2147483648", states),
            (std::vector<int>{2147483647, -2147483647 - 1}));
  // The number rules come first, with the same words.
  for (const char* text : {"", "1,,2", "1,2,", "1,x", "nan", "1e999"})
    EXPECT_EQ(messageOf([&] { parseIntegerList(text, states); }),
              messageOf([&] { parseNumberList(text, states); }))
        << text;
  EXPECT_EQ(messageOf([&] { parseIntegerList("1,2.5", states); }),
            "--start: expected s0,s1,..., got '1,2.5': item 2 is not an integer");
  EXPECT_EQ(messageOf([&] { parseIntegerList("2147483648", states); }),
            "--start: expected s0,s1,..., got '2147483648': item 1 is out of the range of int");
  EXPECT_EQ(messageOf([&] { parseIntegerList("-3e9", states); }),
            "--start: expected s0,s1,..., got '-3e9': item 1 is out of the range of int");
}

}  // namespace
}  // namespace dmg

TEST(ShortestNumber, ReadsBackExactlyWithoutNoise) {
  EXPECT_EQ(dmg::shortestNumber(10), "10");        // not "1e+01"
  EXPECT_EQ(dmg::shortestNumber(16.65), "16.65");  // not "16.649999999999999"
  EXPECT_EQ(dmg::shortestNumber(-0.5), "-0.5");
  EXPECT_EQ(dmg::shortestNumber(0), "0");
  EXPECT_EQ(dmg::shortestNumber(2e9), "2e+09");  // the shorter of the two forms
  EXPECT_EQ(dmg::shortestNumber(1e21), "1e+21");
  EXPECT_EQ(dmg::shortestNumber(std::numeric_limits<double>::infinity()), "inf");
  // Every double reads back as itself (strtod, the library's parser), whatever its size.
  std::mt19937_64 random(7);
  for (int i = 0; i < 100000; ++i) {
    double v;
    const std::uint64_t bits = random();
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = dmg::shortestNumber(v);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    ASSERT_LE(text.size(), 24u) << text;
  }
}
