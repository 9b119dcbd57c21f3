// Nav2's footprint string "[[x, y], ...]" → a robot (the grammar: dmg/scene/shapes.hpp).
#include <charconv>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <system_error>

#include "dmg/scene/shapes.hpp"
#include "scene/detail/scene_checks.hpp"

namespace dmg {

namespace {

/// A recursive-descent reader over the text; every error names the 1-based character where
/// the text stops making sense and what was expected there.
class FootprintReader {
 public:
  explicit FootprintReader(const std::string& text) : s_(text) {}

  Ring read() {
    Ring points;
    skipSpace();
    expect('[', "'[' opening the list of points");
    skipSpace();
    if (peek() != ']') {
      for (;;) {
        points.push_back(point(points.size()));
        skipSpace();
        if (peek() == ']') break;
        expect(',', "',' or ']' after point " + std::to_string(points.size() - 1));
        skipSpace();
      }
    }
    expect(']', "']' closing the list of points");
    skipSpace();
    if (i_ < s_.size()) fail("expected the end of the text after the closing ']'");
    if (points.size() < 3)
      throw detail::FieldError(
          "footprint", "expected at least 3 points [x, y], got " + std::to_string(points.size()));
    return points;
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }

  void skipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }

  [[noreturn]] void fail(const std::string& expected) const {
    std::string got = i_ < s_.size()
                          ? "'" + s_.substr(i_, 16) + (s_.size() - i_ > 16 ? "...'" : "'")
                          : "the end of the text";
    throw detail::FieldError(
        "footprint", "at character " + std::to_string(i_ + 1) + ": " + expected + ", got " + got);
  }

  void expect(char c, const std::string& what) {
    if (peek() != c) fail("expected " + what);
    ++i_;
  }

  Point2 point(std::size_t index) {
    const std::string name = "point " + std::to_string(index);
    expect('[', "'[' opening " + name + " [x, y]");
    skipSpace();
    const double x = number(name + "'s x");
    skipSpace();
    expect(',', "',' between " + name + "'s x and y (a point is [x, y])");
    skipSpace();
    const double y = number(name + "'s y");
    skipSpace();
    expect(']', "']' closing " + name + " (a point is exactly [x, y])");
    return {x, y};
  }

  double number(const std::string& what) {
    const std::size_t start = i_;
    std::size_t end = i_;
    const auto numeric = [](char c) {
      return (c >= '0' && c <= '9') || c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E';
    };
    while (end < s_.size() && numeric(s_[end])) ++end;
    std::size_t from = start;
    if (from < end && s_[from] == '+') ++from;  // from_chars takes no '+'; Nav2's >> does
    double v = 0;
    const auto r = std::from_chars(s_.data() + from, s_.data() + end, v);
    if (end == start || r.ec == std::errc::invalid_argument || r.ptr != s_.data() + end)
      fail("expected a number for " + what);
    if (r.ec == std::errc::result_out_of_range) {
      i_ = start;
      fail("expected a number for " + what + " within double's range");
    }
    i_ = end;
    return v;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace

Ring parseFootprint(const std::string& text) {
  try {
    return FootprintReader(text).read();
  } catch (const detail::FieldError& e) {
    throw std::invalid_argument(std::string("footprint: ") + e.what());
  }
}

Robot robotFromFootprint(const std::string& footprint, const std::string& name) {
  Robot robot;
  try {
    const Ring points = FootprintReader(footprint).read();
    robot.shape = detail::robotShape(PolygonSet{Polygon{points, {}}}, &points, "footprint");
  } catch (const detail::FieldError& e) {
    detail::throwNamed("robot", e);
  }
  robot.name = name;
  robot.source = "footprint";
  return robot;
}

}  // namespace dmg
