// Benchmarking planners under one validity checker (see the header).
#include "dmg/ompl/se2/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "dmg/core/planning_limits.hpp"

namespace dmg {

namespace ob = ::ompl::base;
namespace ot = ::ompl::tools;

namespace {

/// A planner that forwards to another and records the checker's counts and the time of the
/// inner solve() alone. Benchmark's post-run event fires after it has also checked and
/// simplified the path (more isValid calls), so counting there would mix those in.
class CountingPlanner : public ob::Planner {
 public:
  CountingPlanner(ob::PlannerPtr inner, PlanningContext& context, const std::string& suffix)
      : ob::Planner(inner->getSpaceInformation(), inner->getName() + suffix),
        inner_(std::move(inner)),
        context_(context) {
    // What Benchmark reads from the planner it runs: specs, parameters and progress
    // properties (these stay bound to the inner planner).
    specs_ = inner_->getSpecs();
    params_ = inner_->params();
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    context_.resetCounts();
    const ob::MotionValidator& motions = *si_->getMotionValidator();
    const std::uint64_t motions0 = motions.getValidMotionCount() + motions.getInvalidMotionCount();
    const auto t0 = std::chrono::steady_clock::now();
    // Also ends at the first exact solution in the problem definition: for planners that do
    // not stop on a satisfied objective (AORRTC runs to its deadline); the others stop there
    // already.
    const ob::PlannerStatus status = inner_->solve(
        ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef_)));
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    grid_ = context_.gridAnswers();
    fcl_ = context_.exactAnswers();
    motions_ = motions.getValidMotionCount() + motions.getInvalidMotionCount() - motions0;
    return status;
  }
  void setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) override {
    ob::Planner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
  }
  void setup() override {
    ob::Planner::setup();
    inner_->setup();
  }
  void clear() override {
    ob::Planner::clear();
    inner_->clear();
  }
  void checkValidity() override { inner_->checkValidity(); }
  void getPlannerData(ob::PlannerData& data) const override { inner_->getPlannerData(data); }

  std::uint64_t gridChecks() const { return grid_; }
  std::uint64_t fclChecks() const { return fcl_; }
  std::uint64_t motionChecks() const { return motions_; }
  double solveSeconds() const { return seconds_; }

 private:
  ob::PlannerPtr inner_;
  PlanningContext& context_;
  std::uint64_t grid_ = 0, fcl_ = 0, motions_ = 0;
  double seconds_ = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double number(const ot::Benchmark::RunProperties& run, const std::string& key) {
  const auto it = run.find(key);
  return it == run.end() || it->second.empty() ? 0 : std::stod(it->second);
}

/// "P.cfg: line 12", or the source alone for entries not read from a file.
std::string at(const std::string& source, int line) {
  return line > 0 ? source + ": line " + std::to_string(line) : source;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::string plannerLabel(const PlannerEntry& entry) {
  return entry.name.empty() ? entry.type : entry.name;
}

ob::PlannerPtr makeConfiguredPlanner(const PlannerEntry& entry, const ob::SpaceInformationPtr& si,
                                     const std::string& source) {
  ob::PlannerPtr planner;
  try {
    planner = makePlanner(entry.type, si);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(at(source, entry.line) + ": " + e.what());
  }
  if (!entry.name.empty()) planner->setName(entry.name);
  const std::string which =
      "planner '" + entry.type + "'" + (entry.name.empty() ? "" : " ('" + entry.name + "')");
  ob::ParamSet& params = planner->params();
  for (const PlannerParameter& p : entry.parameters) {
    const std::string where =
        at(source, p.line) + ": [planner] key '" + entry.type + "." + p.key + "'";
    if (!params.hasParam(p.key)) {
      std::vector<std::string> names;
      params.getParamNames(names);
      throw std::invalid_argument(where + ": " + which + " has no parameter '" + p.key +
                                  "'; expected one of " + (names.empty() ? "none" : joined(names)));
    }
    // A value is refused by a false return or, for numbers OMPL cannot parse, by an
    // ompl::Exception ("Failed converting string to real number") naming neither.
    bool set = false;
    std::string reason;
    try {
      set = params.setParam(p.key, p.value);
    } catch (const std::exception& e) {
      reason = std::string(" (") + e.what() + ")";
    }
    if (!set) {
      const std::string range = params.getParam(p.key)->getRangeSuggestion();
      throw std::invalid_argument(where + ": " + which + " refused the value '" + p.value + "'" +
                                  reason + (range.empty() ? "" : "; expected a value in " + range));
    }
  }
  return planner;
}

void checkPlannerEntries(const std::vector<PlannerEntry>& entries, const std::string& source) {
  if (entries.empty()) throw std::invalid_argument(source + ": no planners; expected at least one");
  // Constructing a planner and setting its parameters needs a space but no problem.
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(realVectorBounds(Box2{0, 0, 1, 1}));
  const auto si = std::make_shared<ob::SpaceInformation>(space);
  for (const PlannerEntry& entry : entries) makeConfiguredPlanner(entry, si, source);
}

CheckerBenchmark runCheckerBenchmark(PlanningContext& context, const BenchmarkRequest& request,
                                     const std::string& logPath) {
  // OMPL's deadline and byte count overflow beyond these (core/planning_limits.hpp).
  requirePlanningSeconds(request.maxTime, "benchmark time limit (maxTime)");
  if (!(request.maxMemMB > 0 && request.maxMemMB <= kMaxBenchmarkMemoryMB))
    throw std::invalid_argument("benchmark memory limit (maxMemMB): expected megabytes in (0, " +
                                detail::limitText(kMaxBenchmarkMemoryMB) + "], got " +
                                std::to_string(request.maxMemMB));
  if (request.runs < 1 || request.runs > kMaxBenchmarkRuns)
    throw std::invalid_argument("benchmark runs: expected 1 to " +
                                detail::limitText(kMaxBenchmarkRuns) + ", got " +
                                std::to_string(request.runs));
  checkPlannerEntries(request.planners, request.plannerSource);
  std::ofstream log(logPath);  // opened first: fail before the long work
  if (!log) throw std::runtime_error("benchmark log '" + logPath + "': cannot be written");

  CheckerBenchmark result;
  result.checker = context.gridChecker ? CheckerKind::Grid : CheckerKind::Fcl;
  result.logPath = logPath;
  const std::string suffix = std::string("_") + toString(result.checker);

  // First exact solution ends every planner's run (see the header).
  const ob::SpaceInformationPtr si = context.setup->getSpaceInformation();
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(objective->infiniteCost());
  context.setup->setOptimizationObjective(objective);
  context.setup->setup();

  ot::Benchmark bench(*context.setup, request.experiment);
  for (const auto& [key, value] : request.parameters) {
    const std::size_t space = key.rfind(' ');
    bench.addExperimentParameter(key.substr(0, space), key.substr(space + 1), value);
  }
  bench.addExperimentParameter("stop_at_first_solution", "BOOLEAN", "1");
  for (const PlannerEntry& entry : request.planners)
    bench.addPlanner(std::make_shared<CountingPlanner>(
        makeConfiguredPlanner(entry, si, request.plannerSource), context, suffix));
  bench.setPostRunEvent(
      [&request](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
        const auto* p = dynamic_cast<const CountingPlanner*>(planner.get());
        if (!p) return;
        run[kGridChecksColumn] = std::to_string(p->gridChecks());
        run[kFclChecksColumn] = std::to_string(p->fclChecks());
        const double rate =
            p->solveSeconds() > 0 ? (p->gridChecks() + p->fclChecks()) / p->solveSeconds() : 0;
        run[kChecksPerSecondColumn] = ::ompl::toString(rate);
        run[kMotionChecksColumn] = std::to_string(p->motionChecks());
        if (request.afterRun) request.afterRun();
      });

  // Benchmark's own progress bar writes to stdout and its console log to a file in the
  // working directory: both off (the CLI draws dmg::Progress on stderr instead).
  ot::Benchmark::Request req(request.maxTime, request.maxMemMB, request.runs, 0.05,
                             /*displayProgress=*/false, /*saveConsoleOutput=*/false,
                             /*simplify=*/true);
  bench.benchmark(req);
  if (!bench.saveResultsToStream(log) || !log.flush())
    throw std::runtime_error("benchmark log '" + logPath + "': cannot be written");

  const ot::Benchmark::CompleteExperiment& exp = bench.getRecordedExperimentData();
  result.totalSeconds = exp.totalDuration;
  for (std::size_t i = 0; i < exp.planners.size(); ++i) {
    PlannerRuns r;
    r.planner = plannerLabel(request.planners[i]);
    r.logName = exp.planners[i].name;
    std::vector<double> times;
    for (const ot::Benchmark::RunProperties& run : exp.planners[i].runs) {
      ++r.runs;
      const double t = number(run, "time REAL");
      times.push_back(t);
      r.solveSeconds += t;
      if (number(run, "solved BOOLEAN") != 0) ++r.solved;
      r.gridChecks += static_cast<std::uint64_t>(number(run, kGridChecksColumn));
      r.fclChecks += static_cast<std::uint64_t>(number(run, kFclChecksColumn));
      r.motionChecks += static_cast<std::uint64_t>(number(run, kMotionChecksColumn));
    }
    r.medianSeconds = median(times);
    result.planners.push_back(r);
  }
  return result;
}

}  // namespace dmg
