#include "dmg/io/states_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <stdexcept>
#include <vector>

#include "core/detail/input_file.hpp"
#include "dmg/core/se2.hpp"

namespace dmg {

namespace {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\f\v");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\f\v") - b + 1);
}

/// The comma-separated fields of a line, trimmed; "a,b," has an empty third field.
std::vector<std::string> fieldsOf(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t comma; (comma = line.find(',', from)) != std::string::npos; from = comma + 1)
    out.push_back(trimmed(line.substr(from, comma - from)));
  out.push_back(trimmed(line.substr(from)));
  return out;
}

enum class Parsed { Number, NotNumber, NotFinite };

/// strtod on the whole field: "nan" and "inf" parse, and are told apart from text, so that the
/// message can say which field holds a value no wrap can save.
Parsed parse(const std::string& field, double& v) {
  if (field.empty()) return Parsed::NotNumber;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size()) return Parsed::NotNumber;
  return std::isfinite(v) ? Parsed::Number : Parsed::NotFinite;  // overflow is ±inf
}

}  // namespace

void forEachState(const std::string& path, const std::function<void(double, double, double)>& state) {
  // Streamed, so unbounded in size; only a regular file (core/detail/input_file.hpp).
  detail::InputFile file(path, "states file (x,y,theta CSV)");
  std::istream& in = file.stream();
  static const char* const kNames[] = {"x", "y", "theta"};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) detail::stripUtf8Bom(line);  // as spreadsheets on Windows save a CSV
    if (line.empty() || line[0] == '#') continue;
    const std::string at = "states file '" + path + "' line " + std::to_string(number) + ": ";
    const std::vector<std::string> fields = fieldsOf(line);
    double v[3] = {0, 0, 0};
    Parsed parsed[3] = {Parsed::NotNumber, Parsed::NotNumber, Parsed::NotNumber};
    bool numbers = fields.size() == 3;
    for (std::size_t i = 0; numbers && i < 3; ++i) {
      parsed[i] = parse(fields[i], v[i]);
      numbers = parsed[i] != Parsed::NotNumber;
    }
    if (!numbers) {
      if (number == 1 && line.rfind("x", 0) == 0) continue;  // the header
      throw std::runtime_error(at + "expected x,y,theta (three finite numbers), got '" + line + "'");
    }
    for (int i = 0; i < 3; ++i)
      if (parsed[i] == Parsed::NotFinite)
        throw std::runtime_error(at + kNames[i] + " is not a finite number, got '" + fields[i] +
                                 "'; expected x,y,theta (three finite numbers)");
    // θ in OMPL's SE(2) range, which `dmg check` hands the state to: θ + 2πk is the same state.
    state(v[0], v[1], wrapAngleSo2(v[2]));
  }
}

}  // namespace dmg
