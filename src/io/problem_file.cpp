// OMPL.app problem files (*.cfg): a small INI dialect, the one OMPL.app reads with
// boost::program_options, and the one problem format of this project (its `world` and
// `robot` may also name our YAML maps and robots). The keys, and the policy for unknown and
// repeated ones, are in include/dmg/io/world.hpp.
//
// Lines are `[section]`, `key = value`, blank, or comments starting with ';' or '#'; a ';' or
// '#' after whitespace inside a value starts a trailing comment. In [problem] and [benchmark]
// a key may appear once; [planner] keeps every line in file order, since its entries are
// told apart by position (a parameter belongs to the latest `type =` line of its type).
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"
#include "io/detail/world_detail.hpp"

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
  std::string key;
  std::string value;
  int line = 0;
};

struct Section {
  std::map<std::string, Entry> keys;  ///< first occurrence (the only one outside [planner])
  std::vector<Entry> lines;           ///< every key line, in file order
  int line = 0;
};

/// The sections a problem file may have (world.hpp): any other is an error.
const char* const kSections[] = {"problem", "benchmark", "planner"};
/// The one section whose keys may repeat.
const char* const kPlannerSection = "planner";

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
        bool known = false;
        for (const char* k : kSections) known = known || current == k;
        if (!known)
          failLine(line, "section [" + current +
                             "]: unknown; expected [problem], [benchmark] or [planner]");
        Section& sec = sections_[current];
        if (sec.line == 0) sec.line = line;
        continue;
      }
      const auto eq = s.find('=');
      if (eq == std::string::npos)
        failLine(line, "expected '[section]', 'key = value' or a comment, got '" + s + "'");
      const std::string key = trim(s.substr(0, eq));
      if (key.empty()) failLine(line, "expected a key before '='");
      if (current.empty())
        failLine(line, "key '" + key + "' before any section; expected [problem] first");
      std::string value = s.substr(eq + 1);
      for (std::size_t i = 0; i < value.size(); ++i)
        if ((value[i] == ';' || value[i] == '#') &&
            (i == 0 || value[i - 1] == ' ' || value[i - 1] == '\t')) {
          value.resize(i);
          break;
        }
      Section& sec = sections_[current];
      const auto it = sec.keys.find(key);
      if (it != sec.keys.end() && current != kPlannerSection)
        failLine(line, where(current, key) + ": repeated (first at line " +
                           std::to_string(it->second.line) + ")");
      const Entry entry{key, trim(value), line};
      if (it == sec.keys.end()) sec.keys[key] = entry;
      sec.lines.push_back(entry);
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

/// world.hpp's policy: a key the section does not know is an error naming its line and the
/// keys expected (OMPL.app would drop it silently).
void checkKnownKeys(const Ini& ini, const std::string& section,
                    const std::vector<std::string>& known) {
  const Section* sec = ini.section(section);
  if (!sec) return;
  for (const Entry& e : sec->lines) {
    if (std::find(known.begin(), known.end(), e.key) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    ini.failLine(e.line, Ini::where(section, e.key) + ": unknown; expected one of " + list);
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// [planner] lines → entries: `type =` opens one, `type.param = value` joins the latest entry
/// of its type (so two `aps =` lines with their own parameters stay two entries).
std::vector<PlannerEntry> plannerEntries(const Ini& ini) {
  std::vector<PlannerEntry> entries;
  std::vector<int> nameLines;  // per entry: the line of its `type.name`, 0 when none yet
  const Section* sec = ini.section(kPlannerSection);
  if (!sec) return entries;
  for (const Entry& e : sec->lines) {
    const std::string key = lower(e.key);
    const std::string at = Ini::where(kPlannerSection, e.key);
    const auto dot = key.find('.');
    const std::string type = key.substr(0, dot);
    if (type.empty())
      ini.failLine(e.line, at + ": expected 'type =' or 'type.param = value' (a planner "
                                "type before the '.')");
    if (dot == std::string::npos) {
      entries.push_back({type, "", {}, e.line});
      nameLines.push_back(0);
      continue;
    }
    const std::string param = key.substr(dot + 1);
    if (param.empty())
      ini.failLine(e.line, at + ": expected a parameter name after '" + type + ".'");
    std::size_t owner = entries.size();
    for (std::size_t i = entries.size(); i-- > 0;)
      if (entries[i].type == type) {
        owner = i;
        break;
      }
    if (owner == entries.size())
      ini.failLine(e.line, at + ": a parameter before its planner; expected a '" + type +
                               " =' line above it");
    PlannerEntry& entry = entries[owner];
    const std::string ofEntry =
        " of the '" + type + "' entry at line " + std::to_string(entry.line);
    if (param == "name") {
      if (nameLines[owner] != 0)
        ini.failLine(e.line, at + ": repeated" + ofEntry + " (first at line " +
                                 std::to_string(nameLines[owner]) + ")");
      if (e.value.empty()) ini.failLine(e.line, at + ": expected a display name, got nothing");
      entry.name = e.value;
      nameLines[owner] = e.line;
      continue;
    }
    for (const PlannerParameter& p : entry.parameters)
      if (p.key == param)
        ini.failLine(e.line, at + ": repeated" + ofEntry + " (first at line " +
                                 std::to_string(p.line) + ")");
    entry.parameters.push_back({param, e.value, e.line});
  }
  return entries;
}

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

  checkKnownKeys(ini, P,
                 {"name", "robot", "world", "start.x", "start.y", "start.theta", "goal.x", "goal.y",
                  "goal.theta", "volume.min.x", "volume.min.y", "volume.max.x", "volume.max.y",
                  "objective", "objective.threshold", "control", "threshold"});
  checkKnownKeys(ini, "benchmark",
                 {"time_limit", "mem_limit", "run_count", "output", "save_paths"});

  // Numbers first: a malformed file fails before any mesh is read. The thetas are wrapped
  // into OMPL's SE(2) range [−π, π) (wrapAngleSo2), which planning hands them to: θ and
  // θ + 2πk are the same pose, and OMPL.app's own paths end at θ = +π.
  problem.start = {ini.requireNumber(P, "start.x"), ini.requireNumber(P, "start.y"),
                   wrapAngleSo2(ini.optionalNumber(P, "start.theta", 0.0))};
  problem.goal = {ini.requireNumber(P, "goal.x"), ini.requireNumber(P, "goal.y"),
                  wrapAngleSo2(ini.optionalNumber(P, "goal.theta", 0.0))};
  problem.bounds = {ini.requireNumber(P, "volume.min.x"), ini.requireNumber(P, "volume.min.y"),
                    ini.requireNumber(P, "volume.max.x"), ini.requireNumber(P, "volume.max.y")};
  if (!(problem.bounds.minX < problem.bounds.maxX && problem.bounds.minY < problem.bounds.maxY))
    throw std::runtime_error(cfgPath + ": [problem] keys 'volume.min.x/y', 'volume.max.x/y' "
                             "(lines " + std::to_string(ini.find(P, "volume.min.x")->line) + "-" +
                             std::to_string(ini.find(P, "volume.max.y")->line) +
                             "): expected min < max in x and y");

  const auto nonNegative = [&](const char* key, const char* expected) {
    const Entry* e = ini.find("benchmark", key);
    if (!e || e->value.empty()) return 0.0;
    const double v = ini.number("benchmark", key, *e);
    if (v < 0)
      ini.failLine(e->line, Ini::where("benchmark", key) + ": expected " + expected + ", got '" +
                                e->value + "'");
    return v;
  };
  problem.timeLimit = nonNegative("time_limit", "seconds >= 0");
  problem.memLimit = nonNegative("mem_limit", "megabytes >= 0");
  if (const Entry* e = ini.find("benchmark", "run_count"); e && !e->value.empty()) {
    const double v = ini.number("benchmark", "run_count", *e);
    if (v < 0 || v != std::floor(v) || v > 1e9)
      ini.failLine(e->line, Ini::where("benchmark", "run_count") +
                                ": expected an integer >= 0, got '" + e->value + "'");
    problem.runCount = static_cast<int>(v);
  }
  if (const Entry* e = ini.find(P, "objective")) problem.objective = e->value;
  if (const Entry* e = ini.find(P, "objective.threshold"); e && !e->value.empty())
    problem.objectiveThreshold = ini.number(P, "objective.threshold", *e);
  problem.planners = plannerEntries(ini);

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
