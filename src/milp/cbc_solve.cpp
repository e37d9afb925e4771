#include "milp/cbc_solve.h"

#include <CbcEventHandler.hpp>
#include <CbcModel.hpp>
#include <CbcStrategy.hpp>
#include <CoinMessageHandler.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "milp/osi_problem.h"

namespace nctd::milp {

double relative_gap(double objective, double bound) {
  if (!std::isfinite(objective)) return kInf;
  return std::max(0.0, objective - bound) / std::max(std::fabs(objective), 1e-9);
}

namespace {

using Clock = std::chrono::steady_clock;

// CBC reports "no solution" as an objective of about 1e50.
double cbc_objective(const CbcModel& m) {
  return m.bestSolution() ? m.getObjValue() : kInf;
}

// Stops CBC when the token trips (time limit, interrupt), and forwards new
// incumbents, and the bound at most once a second, to the caller's
// on_progress. CBC clones the handler (per thread too), so shared state lives
// behind pointers and a mutex.
class ProgressHandler : public CbcEventHandler {
 public:
  struct Shared {
    StopToken* stop = nullptr;
    ProgressFn callback;
    Clock::time_point start;
    double last_report_s = -1;
    double last_incumbent = kInf;
    std::mutex mutex;
  };
  explicit ProgressHandler(Shared* shared) : shared_(shared) {}
  CbcEventHandler* clone() const override { return new ProgressHandler(*this); }

  CbcAction event(CbcEvent which) override {
    if (!model_) return noAction;
    const bool stopping = shared_->stop->stop_requested();
    if (!shared_->callback) return stopping ? stop : noAction;
    if (which != solution && which != heuristicSolution && which != node && which != treeStatus)
      return stopping ? stop : noAction;
    std::lock_guard<std::mutex> lock(shared_->mutex);
    ProgressEvent p;
    p.seconds = shared_->stop->elapsed_s();
    p.objective = cbc_objective(*model_);
    p.bound = model_->getBestPossibleObjValue();
    p.iteration = model_->getNodeCount();
    p.improved = p.objective < shared_->last_incumbent - 1e-9;
    if (!p.improved && p.seconds - shared_->last_report_s < 1.0) return stopping ? stop : noAction;
    shared_->last_report_s = p.seconds;
    shared_->last_incumbent = std::min(shared_->last_incumbent, p.objective);
    shared_->callback(p);
    return stopping ? stop : noAction;
  }

 private:
  Shared* shared_;
};

// CBC's log goes to stderr so that stdout stays free for the plan (the CLI).
void set_log_levels(CbcModel& model, int log_level) {
  model.messageHandler()->setFilePointer(stderr);
  model.solver()->messageHandler()->setFilePointer(stderr);
  model.setLogLevel(log_level >= 1 ? 1 : 0);
  model.messageHandler()->setLogLevel(log_level >= 1 ? 1 : 0);
  model.solver()->messageHandler()->setLogLevel(log_level >= 2 ? 1 : 0);
  model.solver()->setHintParam(OsiDoReducePrint, log_level < 2, OsiHintTry);
}

}  // namespace

CbcOutcome run_cbc(const LinearProgram& lp, const CbcSettings& settings) {
  CbcOutcome out;
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  load_problem(lp, solver);
  CbcModel model(solver);  // CbcModel works on its own clone
  set_log_levels(model, settings.log_level);
  model.setUseElapsedTime(true);  // the time limit is wall clock, not CPU
  model.setRandomSeed(settings.seed);
  if (settings.threads > 1) model.setNumberThreads(settings.threads);
  // Prove optimality to our tolerance: CBC's default cutoff increment (1e-5)
  // would accept solutions that far from the optimum.
  model.setDblParam(CbcModel::CbcCutoffIncrement, 1e-9);
  model.setAllowableGap(1e-9);
  model.setAllowableFractionGap(0.0);

  // Root LP relaxation (before cuts): the LP bound of the result.
  model.initialSolve();
  if (model.solver()->isProvenPrimalInfeasible()) {
    out.status = Status::Infeasible;
    return out;
  }
  if (!model.solver()->isProvenOptimal()) {
    out.error = "CBC could not solve the root LP relaxation";
    return out;
  }
  out.lp_bound = model.solver()->getObjValue();

  if (settings.warm_start) {
    const std::vector<double>& ws = *settings.warm_start;
    // check = true: CBC verifies feasibility and keeps the vector only if it holds.
    model.setBestSolution(ws.data(), static_cast<int>(ws.size()), lp.objective_value(ws), true);
    out.warm_start_accepted = model.bestSolution() != nullptr;
  }

  // Out of time (or interrupted) already after the root LP: CBC's first cut
  // pass alone can take seconds and checks the clock only after it, so do not
  // start branch-and-bound; the warm start, if any, is the incumbent and the
  // root LP the bound.
  if (settings.stop->stop_requested()) {
    out.best_bound = out.lp_bound;
    if (model.bestSolution()) {
      out.objective = cbc_objective(model);
      out.values.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
      out.status = Status::Feasible;
    } else {
      out.status = Status::NoSolution;
    }
    return out;
  }

  ProgressHandler::Shared shared;
  shared.stop = settings.stop;
  shared.callback = settings.on_progress;
  shared.start = Clock::now();
  ProgressHandler handler(&shared);
  model.passInEventHandler(&handler);  // cloned by CbcModel
  // Standard cut generators and heuristics, no preprocessing (which would
  // need the warm start mapped into the presolved space).
  CbcStrategyDefault strategy(1, 5, 5);
  model.setStrategy(strategy);
  // CBC counts its limit from here; model building, the warm start and the
  // root LP above already used part of ours.
  model.setMaximumSeconds(std::min(settings.stop->remaining_s(), 1e9));
  // CBC calls the event handler only between nodes and at solutions, and
  // its root cut loop and heuristics can run for many seconds without one;
  // they all check the maximum time, though. So a watchdog turns an
  // interrupt into "time is up" for CBC. (A double store racing with CBC's
  // reads of the limit: benign on the platforms we build for.)
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    while (!finished.load()) {
      if (settings.stop->stop_requested()) {
        model.setMaximumSeconds(0);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  model.branchAndBound();
  finished.store(true);
  watchdog.join();

  out.nodes = model.getNodeCount();
  out.objective = cbc_objective(model);
  out.best_bound = model.getBestPossibleObjValue();
  if (model.bestSolution())
    out.values.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
  // CBC codes -> ours, once: status 0 = search finished, 1 = stopped on a
  // limit, 2 = abandoned; secondary 1 = LP infeasible.
  const bool has_solution = model.bestSolution() != nullptr;
  if (model.status() == 0 && model.isProvenOptimal() && has_solution) {
    out.status = Status::Optimal;
    out.best_bound = std::min(out.best_bound, out.objective);
  } else if (model.status() == 0 && (model.isProvenInfeasible() || !has_solution)) {
    out.status = Status::Infeasible;
  } else if (model.status() == 1 || settings.stop->stop_requested()) {
    out.status = has_solution ? Status::Feasible : Status::NoSolution;
  } else {
    out.error = "CBC abandoned the search (status " + std::to_string(model.status()) + ", secondary " +
                std::to_string(model.secondaryStatus()) + ")";
  }
  return out;
}

}  // namespace nctd::milp
