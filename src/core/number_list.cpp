#include "dmg/core/number_list.hpp"

#include <charconv>
#include <climits>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace dmg {
namespace {

constexpr const char* kSpaces = " \t";

std::string itemName(const NumberList& list, std::size_t i) {
  return i < list.fields.size() ? list.fields[i] : "item " + std::to_string(i + 1);
}

[[noreturn]] void refuse(const std::string& text, const NumberList& list, const std::string& why) {
  throw std::invalid_argument(list.option + ": expected " + list.form + ", got '" + text +
                              "': " + why);
}

// The items as written: one more than the commas, empty ones included.
std::vector<std::string> splitItems(const std::string& text) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  for (std::size_t comma; (comma = text.find(',', begin)) != std::string::npos; begin = comma + 1)
    items.push_back(text.substr(begin, comma - begin));
  items.push_back(text.substr(begin));
  return items;
}

}  // namespace

std::vector<double> parseNumberList(const std::string& text, const NumberList& list) {
  const std::vector<std::string> items = splitItems(text);
  std::vector<double> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::size_t first = items[i].find_first_not_of(kSpaces);
    if (first == std::string::npos) {
      if (items.size() == 1) refuse(text, list, "nothing");
      refuse(text, list,
             i + 1 == items.size() ? "a trailing comma" : itemName(list, i) + " is empty");
    }
    const std::string item = items[i].substr(first, items[i].find_last_not_of(kSpaces) + 1 - first);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    // strtod skips leading white space of its own: a newline before the number is no number.
    if (end != item.c_str() + item.size() || std::isspace(static_cast<unsigned char>(item[0])))
      refuse(text, list, itemName(list, i) + " '" + item + "' is not a number");
    if (!std::isfinite(v)) refuse(text, list, itemName(list, i) + " is not a finite number");
    if (!(v >= list.min)) {
      std::ostringstream min;
      min << list.min;
      refuse(text, list, itemName(list, i) + " is below " + min.str());
    }
    out.push_back(v);
  }
  if (list.count != 0 && out.size() != list.count)
    refuse(text, list,
           std::to_string(out.size()) + (out.size() == 1 ? " number" : " numbers") + ", not " +
               std::to_string(list.count));
  return out;
}

std::vector<int> parseIntegerList(const std::string& text, const NumberList& list) {
  const std::vector<double> numbers = parseNumberList(text, list);
  std::vector<int> out;
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const double v = numbers[i];
    if (v != std::floor(v)) refuse(text, list, itemName(list, i) + " is not an integer");
    if (v < INT_MIN || v > INT_MAX)
      refuse(text, list, itemName(list, i) + " is out of the range of int");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

NumberList poseList(const std::string& option) {
  return {option, "x,y,theta (three finite numbers: m, m, rad)", 3, {"x", "y", "theta"}};
}

Pose2 parsePose(const std::string& text, const std::string& option) {
  const std::vector<double> v = parseNumberList(text, poseList(option));
  // θ in OMPL's SO(2) range, as every angle read: θ and θ + 2πk are the same frame.
  return {v[0], v[1], wrapAngleSo2(v[2])};
}

PoseTolerance parsePoseTolerance(const std::string& text, const std::string& option) {
  const std::vector<double> v = parseNumberList(
      text, {option, "POS,ANG (two non-negative numbers: m, rad)", 2, {"POS", "ANG"}, 0});
  return {v[0], v[1]};
}

std::string shortestNumber(double v) {
  char text[32];  // the longest shortest form of a double is 24 characters
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

}  // namespace dmg
