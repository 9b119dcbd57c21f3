// OMPL.app problem files (*.cfg): a small INI dialect, the one OMPL.app reads with
// boost::program_options, and the one problem format of this project (its `world` and
// `robot` may also name our YAML maps and robots).
//
// Lines are `[section]`, `key = value`, blank, or comments starting with ';' or '#'; a ';' or
// '#' after whitespace inside a value starts a trailing comment. A key may appear once per
// section.
//   [problem]   robot, world (paths relative to the .cfg's folder), start.x, start.y,
//               goal.x, goal.y, volume.min.x/y, volume.max.x/y are required; start.theta
//               and goal.theta default to 0; name defaults to the file's stem. Other keys
//               (objective, control, ...) are accepted and ignored.
//   [benchmark] time_limit (seconds >= 0), run_count (integer >= 0): optional.
//   [planner]   each key names a planner (`rrt=`), `rrt.range = 5` lines set parameters: the
//               planner list is the distinct names before the first '.', in file order.
// Other sections are ignored.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "world_detail.hpp"

namespace dmg {

namespace {

constexpr std::size_t kMaxCfgBytes = std::size_t{16} << 20;  // a problem file is a few lines

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\f\v");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\f\v");
  return s.substr(b, e - b + 1);
}

struct Entry {
  std::string value;
  int line = 0;
};

struct Section {
  std::map<std::string, Entry> keys;
  std::vector<std::string> order;
  int line = 0;
};

class Ini {
 public:
  explicit Ini(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void failLine(int line, const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(line) + ": " + what);
  }

  void parse(const std::string& text) {
    std::istringstream in(text);
    std::string raw, current;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const std::string s = trim(raw);
      if (s.empty() || s[0] == ';' || s[0] == '#') continue;
      if (s[0] == '[') {
        if (s.back() != ']') failLine(line, "expected a section header '[name]', got '" + s + "'");
        current = trim(s.substr(1, s.size() - 2));
        if (current.empty()) failLine(line, "expected a section name inside '[]'");
        Section& sec = sections_[current];
        if (sec.line == 0) sec.line = line;
        continue;
      }
      const auto eq = s.find('=');
      if (eq == std::string::npos)
        failLine(line, "expected '[section]', 'key = value' or a comment, got '" + s + "'");
      const std::string key = trim(s.substr(0, eq));
      if (key.empty()) failLine(line, "expected a key before '='");
      std::string value = s.substr(eq + 1);
      for (std::size_t i = 0; i < value.size(); ++i)
        if ((value[i] == ';' || value[i] == '#') &&
            (i == 0 || value[i - 1] == ' ' || value[i - 1] == '\t')) {
          value.resize(i);
          break;
        }
      Section& sec = sections_[current];
      if (const auto it = sec.keys.find(key); it != sec.keys.end())
        failLine(line, where(current, key) + ": repeated (first at line " +
                           std::to_string(it->second.line) + ")");
      sec.keys[key] = {trim(value), line};
      sec.order.push_back(key);
    }
  }

  static std::string where(const std::string& section, const std::string& key) {
    return "[" + section + "] key '" + key + "'";
  }

  const Section* section(const std::string& name) const {
    const auto it = sections_.find(name);
    return it == sections_.end() ? nullptr : &it->second;
  }

  const Entry* find(const std::string& section, const std::string& key) const {
    const Section* s = this->section(section);
    if (!s) return nullptr;
    const auto it = s->keys.find(key);
    return it == s->keys.end() ? nullptr : &it->second;
  }

  const Entry& require(const std::string& section, const std::string& key,
                       const std::string& expected) const {
    const Entry* e = find(section, key);
    if (!e || e->value.empty())
      throw std::runtime_error(path_ + ": " + where(section, key) +
                               (e ? " (line " + std::to_string(e->line) + ")" : "") +
                               ": missing; expected " + expected);
    return *e;
  }

  double number(const std::string& section, const std::string& key, const Entry& e) const {
    const char* begin = e.value.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      failLine(e.line, where(section, key) + ": expected a finite number, got '" + e.value + "'");
    return v;
  }

  double requireNumber(const std::string& section, const std::string& key) const {
    return number(section, key, require(section, key, "a number"));
  }

  double optionalNumber(const std::string& section, const std::string& key, double dflt) const {
    const Entry* e = find(section, key);
    return e && !e->value.empty() ? number(section, key, *e) : dflt;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, Section> sections_;
};

}  // namespace

Problem loadProblem(const std::string& cfgPath, const WorldOptions& options) {
  Ini ini(cfgPath);
  ini.parse(detail::readTextFile(cfgPath, kMaxCfgBytes, "problem file"));
  if (!ini.section("problem"))
    throw std::runtime_error(cfgPath + ": section [problem]: missing; expected robot, world, "
                             "start, goal and volume keys");
  const std::string P = "problem";

  Problem problem;
  problem.source = cfgPath;
  const Entry* nameEntry = ini.find(P, "name");
  problem.name = nameEntry && !nameEntry->value.empty() ? nameEntry->value : detail::fileStem(cfgPath);

  // Numbers first: a malformed file fails before any mesh is read.
  problem.start = {ini.requireNumber(P, "start.x"), ini.requireNumber(P, "start.y"),
                   ini.optionalNumber(P, "start.theta", 0.0)};
  problem.goal = {ini.requireNumber(P, "goal.x"), ini.requireNumber(P, "goal.y"),
                  ini.optionalNumber(P, "goal.theta", 0.0)};
  problem.bounds = {ini.requireNumber(P, "volume.min.x"), ini.requireNumber(P, "volume.min.y"),
                    ini.requireNumber(P, "volume.max.x"), ini.requireNumber(P, "volume.max.y")};
  if (!(problem.bounds.minX < problem.bounds.maxX && problem.bounds.minY < problem.bounds.maxY))
    throw std::runtime_error(cfgPath + ": [problem] keys 'volume.min.x/y', 'volume.max.x/y' "
                             "(lines " + std::to_string(ini.find(P, "volume.min.x")->line) + "-" +
                             std::to_string(ini.find(P, "volume.max.y")->line) +
                             "): expected min < max in x and y");

  if (ini.find("benchmark", "time_limit")) {
    const Entry& e = *ini.find("benchmark", "time_limit");
    problem.timeLimit = ini.optionalNumber("benchmark", "time_limit", 0.0);
    if (problem.timeLimit < 0)
      ini.failLine(e.line, Ini::where("benchmark", "time_limit") +
                               ": expected seconds >= 0, got '" + e.value + "'");
  }
  if (const Entry* e = ini.find("benchmark", "run_count"); e && !e->value.empty()) {
    const double v = ini.number("benchmark", "run_count", *e);
    if (v < 0 || v != std::floor(v) || v > 1e9)
      ini.failLine(e->line, Ini::where("benchmark", "run_count") +
                                ": expected an integer >= 0, got '" + e->value + "'");
    problem.runCount = static_cast<int>(v);
  }
  if (const Section* planners = ini.section("planner"))
    for (const std::string& key : planners->order) {
      const std::string name = key.substr(0, key.find('.'));
      bool seen = false;
      for (const auto& p : problem.planners) seen = seen || p == name;
      if (!seen && !name.empty()) problem.planners.push_back(name);
    }

  const Entry& worldEntry = ini.require(P, "world", "the world file (relative to the .cfg)");
  const Entry& robotEntry = ini.require(P, "robot", "the robot file (relative to the .cfg)");
  try {
    problem.world = loadWorld(detail::resolveRelative(cfgPath, worldEntry.value), options);
  } catch (const std::runtime_error& e) {
    ini.failLine(worldEntry.line, Ini::where(P, "world") + ": " + e.what());
  }
  try {
    problem.robot = loadRobot(detail::resolveRelative(cfgPath, robotEntry.value));
  } catch (const std::runtime_error& e) {
    ini.failLine(robotEntry.line, Ini::where(P, "robot") + ": " + e.what());
  }
  return problem;
}

}  // namespace dmg
