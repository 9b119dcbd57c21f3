// OMPL.app problem files (*.cfg): a small INI dialect, the one OMPL.app reads with
// boost::program_options, and the one problem format of this project (its `world` and
// `robot` may also name our YAML maps and robots). The keys, and the policy for unknown and
// repeated ones, are in include/dmg/io/world.hpp.
//
// Lines are `[section]`, `key = value`, blank, or comments starting with ';' or '#'; a ';' or
// '#' after whitespace inside a value starts a trailing comment. In [problem] and [benchmark]
// a key may appear once; [planner] keeps every line in file order, since its entries are
// told apart by position (a parameter belongs to the latest `type =` line of its type).
//
// Linear in the file's lines: a [planner] section of 10^5 parameter lines (16 MiB allows
// some 400 000) is read by hash look-ups, never by scanning the lines before it.
// Everything quoted from the file in a message goes through shown(), so a byte that prints
// as nothing (a UTF-8 byte order mark, a control character) is visible as \xHH.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "dmg/core/planning_limits.hpp"
#include "dmg/core/se2.hpp"
#include "io/detail/world_detail.hpp"

namespace dmg {

namespace {

constexpr std::size_t kMaxCfgBytes = std::size_t{16} << 20;  // a problem file is a few lines
// The volume's and the headings' bounds, shared with the CLI, and why: core/planning_limits.hpp.
constexpr double kMaxCoordinate = kMaxProblemCoordinate;

/// `text` with every byte outside printable ASCII written as \xHH: a message never holds an
/// invisible or partial character (a UTF-8 BOM reads as \xEF\xBB\xBF).
std::string shown(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
      continue;
    }
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02X", c);
    out += hex;
  }
  return out;
}

/// %.17g: a number as the reader took it.
std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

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
        if (s.back() != ']')
          failLine(line, "expected a section header '[name]', got '" + shown(s) + "'");
        current = trim(s.substr(1, s.size() - 2));
        if (current.empty()) failLine(line, "expected a section name inside '[]'");
        bool known = false;
        for (const char* k : kSections) known = known || current == k;
        if (!known)
          failLine(line, "section [" + shown(current) +
                             "]: unknown; expected [problem], [benchmark] or [planner]");
        Section& sec = sections_[current];
        if (sec.line == 0) sec.line = line;
        continue;
      }
      const auto eq = s.find('=');
      if (eq == std::string::npos)
        failLine(line, "expected '[section]', 'key = value' or a comment, got '" + shown(s) + "'");
      const std::string key = trim(s.substr(0, eq));
      if (key.empty()) failLine(line, "expected a key before '='");
      if (current.empty())
        failLine(line, "key '" + shown(key) + "' before any section; expected [problem] first");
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
    return "[" + shown(section) + "] key '" + shown(key) + "'";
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
      failLine(e.line,
               where(section, key) + ": expected a finite number, got '" + shown(e.value) + "'");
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
/// of its type (so two `aps =` lines with their own parameters stay two entries). The latest
/// entry of each type, and each entry's parameter lines, are hash maps: one look-up a line.
std::vector<PlannerEntry> plannerEntries(const Ini& ini) {
  std::vector<PlannerEntry> entries;
  struct Seen {
    int nameLine = 0;                                 ///< the line of `type.name`, 0 when none yet
    std::unordered_map<std::string, int> parameters;  ///< parameter → its line
  };
  std::vector<Seen> seen;                               // per entry
  std::unordered_map<std::string, std::size_t> latest;  // type → its latest entry
  const Section* sec = ini.section(kPlannerSection);
  if (!sec) return entries;
  for (const Entry& e : sec->lines) {
    const std::string key = lower(e.key);
    const auto dot = key.find('.');
    const std::string type = key.substr(0, dot);
    const auto at = [&] { return Ini::where(kPlannerSection, e.key); };  // only when failing
    if (type.empty())
      ini.failLine(e.line, at() +
                               ": expected 'type =' or 'type.param = value' (a planner "
                               "type before the '.')");
    if (dot == std::string::npos) {
      latest[type] = entries.size();
      entries.push_back({type, "", {}, e.line});
      seen.emplace_back();
      continue;
    }
    const std::string param = key.substr(dot + 1);
    if (param.empty())
      ini.failLine(e.line, at() + ": expected a parameter name after '" + shown(type) + ".'");
    const auto owner = latest.find(type);
    if (owner == latest.end())
      ini.failLine(e.line, at() + ": a parameter before its planner; expected a '" + shown(type) +
                               " =' line above it");
    PlannerEntry& entry = entries[owner->second];
    Seen& lines = seen[owner->second];
    const auto ofEntry = [&] {
      return " of the '" + shown(type) + "' entry at line " + std::to_string(entry.line);
    };
    if (param == "name") {
      if (lines.nameLine != 0)
        ini.failLine(e.line, at() + ": repeated" + ofEntry() + " (first at line " +
                                 std::to_string(lines.nameLine) + ")");
      if (e.value.empty()) ini.failLine(e.line, at() + ": expected a display name, got nothing");
      entry.name = e.value;
      lines.nameLine = e.line;
      continue;
    }
    const auto [first, added] = lines.parameters.emplace(param, e.line);
    if (!added)
      ini.failLine(e.line, at() + ": repeated" + ofEntry() + " (first at line " +
                               std::to_string(first->second) + ")");
    entry.parameters.push_back({param, e.value, e.line});
  }
  return entries;
}

}  // namespace

Problem loadProblem(const std::string& cfgPath, const WorldOptions& options) {
  Ini ini(cfgPath);
  ini.parse(detail::readTextFile(cfgPath, kMaxCfgBytes, "problem file"));
  if (!ini.section("problem"))
    throw std::runtime_error(cfgPath +
                             ": section [problem]: missing; expected robot, world, "
                             "start, goal and volume keys");
  const std::string P = "problem";

  Problem problem;
  problem.source = cfgPath;
  const Entry* nameEntry = ini.find(P, "name");
  problem.name =
      nameEntry && !nameEntry->value.empty() ? nameEntry->value : detail::fileStem(cfgPath);

  checkKnownKeys(ini, P,
                 {"name", "robot", "world", "start.x", "start.y", "start.theta", "goal.x", "goal.y",
                  "goal.theta", "volume.min.x", "volume.min.y", "volume.max.x", "volume.max.y",
                  "objective", "objective.threshold", "control", "threshold"});
  checkKnownKeys(ini, "benchmark",
                 {"time_limit", "mem_limit", "run_count", "output", "save_paths"});

  // Numbers first: a malformed file fails before any mesh is read. The thetas are wrapped
  // into OMPL's SE(2) range [−π, π) (wrapAngleSo2), which planning hands them to: θ and
  // θ + 2πk are the same pose, and OMPL.app's own paths end at θ = +π.
  const auto heading = [&](const char* key) {
    const Entry* e = ini.find(P, key);
    if (!e || e->value.empty()) return 0.0;
    const double v = ini.number(P, key, *e);
    if (std::abs(v) > kMaxHeading)
      ini.failLine(e->line, Ini::where(P, key) + ": " + exact(v) +
                                " rad is beyond +-1e6 rad, where a double's spacing (" +
                                exact(std::nextafter(std::abs(v), HUGE_VAL) - std::abs(v)) +
                                " rad here) no longer holds a heading; expected an angle within "
                                "+-1e6 rad (it is wrapped into [-pi, pi))");
    return wrapAngleSo2(v);
  };
  const auto coordinate = [&](const char* key) {
    const double v = ini.requireNumber(P, key);
    if (std::abs(v) > kMaxCoordinate)
      ini.failLine(ini.find(P, key)->line,
                   Ini::where(P, key) + ": " + exact(v) +
                       " m is beyond +-1e9 m, the bound of "
                       "every world's coordinates; expected a volume within +-1e9 m");
    return v;
  };
  problem.start = {ini.requireNumber(P, "start.x"), ini.requireNumber(P, "start.y"),
                   heading("start.theta")};
  problem.goal = {ini.requireNumber(P, "goal.x"), ini.requireNumber(P, "goal.y"),
                  heading("goal.theta")};
  problem.bounds = {coordinate("volume.min.x"), coordinate("volume.min.y"),
                    coordinate("volume.max.x"), coordinate("volume.max.y")};
  if (!(problem.bounds.minX < problem.bounds.maxX && problem.bounds.minY < problem.bounds.maxY))
    throw std::runtime_error(cfgPath +
                             ": [problem] keys 'volume.min.x/y', 'volume.max.x/y' "
                             "(lines " +
                             std::to_string(ini.find(P, "volume.min.x")->line) + "-" +
                             std::to_string(ini.find(P, "volume.max.y")->line) +
                             "): expected min < max in x and y");

  // The budgets are bounded by what OMPL represents (core/planning_limits.hpp), as the CLI's
  // options are: beyond, a time limit's deadline overflows and every run fails at once.
  const auto budget = [&](const char* key, const char* unit, double max, bool integer,
                          const char* why) {
    const Entry* e = ini.find("benchmark", key);
    if (!e || e->value.empty()) return 0.0;
    const double v = ini.number("benchmark", key, *e);
    if (v < 0 || v > max || (integer && v != std::floor(v)))
      ini.failLine(e->line, Ini::where("benchmark", key) + ": expected " +
                                (integer ? "an integer" : "a number") + " of " + unit + " in [0, " +
                                detail::limitText(max) + "], got '" + shown(e->value) + "'" +
                                (v > max ? std::string(" (") + why + ")" : std::string()));
    return v;
  };
  problem.timeLimit = budget("time_limit", "seconds", kMaxPlanningSeconds, false,
                             "OMPL's deadline, now + seconds in 64-bit nanoseconds, is "
                             "representable up to that");
  problem.memLimit = budget("mem_limit", "megabytes", kMaxBenchmarkMemoryMB, false,
                            "OMPL counts memory in 64-bit bytes");
  problem.runCount = static_cast<int>(budget("run_count", "runs", kMaxBenchmarkRuns, true,
                                             "OMPL's Benchmark keeps every run in memory"));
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
