// Benchmarking planners under one validity checker (see the header).
#include "dmg/ompl/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/tools/benchmark/Benchmark.h>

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
        inner_(std::move(inner)), context_(context) {
    // What Benchmark reads from the planner it runs: specs, parameters and progress
    // properties (these stay bound to the inner planner).
    specs_ = inner_->getSpecs();
    params_ = inner_->params();
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    context_.resetCounts();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = inner_->solve(ptc);
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    grid_ = context_.gridAnswers();
    fcl_ = context_.fclAnswers();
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
  double solveSeconds() const { return seconds_; }

 private:
  ob::PlannerPtr inner_;
  PlanningContext& context_;
  std::uint64_t grid_ = 0, fcl_ = 0;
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

}  // namespace

CheckerBenchmark runCheckerBenchmark(PlanningContext& context, const BenchmarkRequest& request,
                                     const std::string& logPath) {
  for (const std::string& name : request.planners) makePlanner(name, context.setup->getSpaceInformation());
  if (request.planners.empty()) throw std::invalid_argument("benchmark: no planners");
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
  for (const std::string& name : request.planners)
    bench.addPlanner(std::make_shared<CountingPlanner>(makePlanner(name, si), context, suffix));
  bench.setPostRunEvent([&request](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
    const auto* p = dynamic_cast<const CountingPlanner*>(planner.get());
    if (!p) return;
    run[kGridChecksColumn] = std::to_string(p->gridChecks());
    run[kFclChecksColumn] = std::to_string(p->fclChecks());
    const double rate = p->solveSeconds() > 0 ? (p->gridChecks() + p->fclChecks()) / p->solveSeconds() : 0;
    run[kChecksPerSecondColumn] = ::ompl::toString(rate);
    if (request.afterRun) request.afterRun();
  });

  // Benchmark's own progress bar writes to stdout and its console log to a file in the
  // working directory: both off (the CLI draws dmg::Progress on stderr instead).
  ot::Benchmark::Request req(request.maxTime, request.maxMemMB, request.runs, 0.05,
                             /*displayProgress=*/false, /*saveConsoleOutput=*/false, /*simplify=*/true);
  bench.benchmark(req);
  if (!bench.saveResultsToStream(log) || !log.flush())
    throw std::runtime_error("benchmark log '" + logPath + "': cannot be written");

  const ot::Benchmark::CompleteExperiment& exp = bench.getRecordedExperimentData();
  result.totalSeconds = exp.totalDuration;
  for (std::size_t i = 0; i < exp.planners.size(); ++i) {
    PlannerRuns r;
    r.planner = request.planners[i];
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
    }
    r.medianSeconds = median(times);
    result.planners.push_back(r);
  }
  return result;
}

}  // namespace dmg
