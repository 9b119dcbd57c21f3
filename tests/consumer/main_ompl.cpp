// Plans through a small polygon world with OMPL and the installed dmg::ompl grid checker:
// exit code 0 when RRTConnect finds a valid path.
#include <ompl/base/spaces/SE2StateSpace.h>

#include <iostream>
#include <memory>

#include "dmg/ompl/se2/planning.hpp"

int main() {
  dmg::Problem p;
  p.source = "consumer";
  p.world.obstacles = dmg::normalize({dmg::Polygon{{{4, 0}, {6, 0}, {6, 7}, {4, 7}}, {}}});
  p.world.source = "consumer world";
  p.robot.shape = dmg::normalize({dmg::circlePolygon(0, 0, 0.4)});
  p.robot.source = "consumer robot";
  p.start = {2, 2, 0};
  p.goal = {8, 2, 0};
  p.bounds = {0, 0, 10, 10};
  dmg::PlanningOptions o;
  o.grid.cell = 0.1;
  o.grid.orientations = 8;
  o.grid.progress = false;
  o.gridCache = "consumer-grid.dmgc";
  dmg::PlanningContext c = dmg::makePlanningContext(p, o);
  const dmg::PlanOutcome out = dmg::solvePlan(c, "rrtconnect", 5.0);
  std::cout << "consumer_ompl: solved " << out.solved << ", grid " << out.gridAnswers << ", fcl "
            << out.exactAnswers << "\n";
  return out.solved && out.pathValid ? 0 : 1;
}
