// A planning problem: a scene, start and goal poses, the state space's bounds, and what
// OMPL.app's .cfg says about benchmarking it (read by loadProblem, dmg/io/world.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dmg/scene/world.hpp"

namespace dmg {

/// One `type.param = value` line of a [planner] entry.
struct PlannerParameter {
  std::string key;    ///< after the type's '.': "range"
  std::string value;  ///< as written: "2.5"
  int line = 0;       ///< in the .cfg
};

/// One [planner] entry of a problem file: a `type =` line and the parameter lines after it.
struct PlannerEntry {
  std::string type;  ///< the planner key, lower case: "rrtconnect", "aps"
  std::string name;  ///< `type.name`, the display name; "" = the planner's own OMPL name
  std::vector<PlannerParameter> parameters;  ///< the other `type.param` lines, in file order
  int line = 0;                              ///< of the `type =` line; 0 when not read from a file
};

struct Problem {
  std::string name;
  std::string source;  ///< the .cfg
  World world;
  Robot robot;
  Pose2 start;
  Pose2 goal;
  Box2 bounds;            ///< the state space's x–y bounds (volume.min/max)
  double timeLimit = 0;   ///< [benchmark] time_limit, 0 when absent
  double memLimit = 0;    ///< [benchmark] mem_limit in MB, 0 when absent
  int runCount = 0;       ///< [benchmark] run_count, 0 when absent
  std::string objective;  ///< [problem] objective as written ("" when absent); not applied
  std::optional<double> objectiveThreshold;  ///< [problem] objective.threshold; not applied
  std::vector<PlannerEntry> planners;        ///< [planner] entries, in file order
};

}  // namespace dmg
