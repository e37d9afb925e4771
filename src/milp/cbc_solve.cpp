#include "milp/cbc_solve.h"

#include <CbcEventHandler.hpp>
#include <CbcModel.hpp>
#include <CbcStrategy.hpp>
#include <ClpSolve.hpp>
#include <CoinMessageHandler.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "milp/clp_stop.h"
#include "milp/osi_problem.h"

namespace nctd::milp {

double relative_gap(double objective, double bound) {
  if (!std::isfinite(objective)) return kInf;
  return std::max(0.0, objective - bound) / std::max(std::fabs(objective), 1e-9);
}

namespace {

using Clock = std::chrono::steady_clock;

// CBC reports "no solution" as an objective of about 1e50.
double cbc_objective(const CbcModel& m) { return m.bestSolution() ? m.getObjValue() : kInf; }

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
  // Handing the model to CBC copies its matrix several times (ours -> Osi ->
  // CbcModel's clone -> Clp's presolve), seconds at N = 150 that poll
  // nothing; so between these steps, a stop returns at once with the warm
  // start as it is (when verified against every row) and no bound.
  auto stopped_before_cbc = [&] {
    if (!settings.stop->stop_requested()) return false;
    if (settings.warm_start && settings.warm_start_verified) {
      out.values = *settings.warm_start;
      out.objective = lp.objective_value(out.values);
      out.warm_start_accepted = true;
      out.status = Status::Feasible;
    } else {
      out.status = Status::NoSolution;
    }
    return true;
  };
  if (stopped_before_cbc()) return out;
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  load_problem(lp, solver);
  if (settings.dual_simplex) {
    // Clp's automatic choice for LPs with far more columns than rows ("sprint") prints to stdout unasked
    // ("N slacks added" in ClpSolve.cpp), where the CLI writes its JSON; the dual simplex does not.
    ClpSolve options;
    options.setSolveType(ClpSolve::useDual);
    solver.setSolveOptions(options);
  }
  ClpStopHandler::Flags lp_stop;  // see ClpStopHandler
  {
    ClpStopHandler clp_stop(settings.stop, &lp_stop);
    solver.getModelPtr()->passInEventHandler(&clp_stop);  // cloned, and cloned again with the solver
  }
  if (stopped_before_cbc()) return out;
  CbcModel model(solver);  // CbcModel works on its own clone
  if (stopped_before_cbc()) return out;
  set_log_levels(model, settings.log_level);
  model.setUseElapsedTime(true);  // the time limit is wall clock, not CPU
  model.setRandomSeed(settings.seed);
  if (settings.threads > 1) model.setNumberThreads(settings.threads);
  // Prove optimality to our tolerance: CBC's default cutoff increment (1e-5)
  // would accept solutions that far from the optimum.
  model.setDblParam(CbcModel::CbcCutoffIncrement, 1e-9);
  model.setAllowableGap(1e-9);
  model.setAllowableFractionGap(0.0);

  // What a stopped run returns: the incumbent CBC holds (the warm start at
  // least, when accepted) and a bound known to be valid.
  auto stopped_outcome = [&](double bound) {
    out.best_bound = bound;
    if (model.bestSolution()) {
      out.values.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
      // From the columns: after a stop inside an LP, CBC's own objective
      // value may be its "none" (1e50) though it holds the solution.
      out.objective = lp.objective_value(out.values);
      out.status = Status::Feasible;
    } else {
      out.status = Status::NoSolution;
    }
  };

  // The warm start as CBC's incumbent: taken as it is when the caller
  // verified it against every row; else check = true, CBC verifies it (an LP
  // with the integers fixed, stopped by the token like the others) and keeps
  // it only if it holds.
  auto offer_warm_start = [&] {
    if (!settings.warm_start) return;
    const std::vector<double>& ws = *settings.warm_start;
    model.setBestSolution(ws.data(), static_cast<int>(ws.size()), lp.objective_value(ws),
                          !settings.warm_start_verified);
    out.warm_start_accepted = model.bestSolution() != nullptr;
  };

  // Root LP relaxation (before cuts): the LP bound of the result.
  model.initialSolve();
  if (lp_stop.fired.load()) {  // stopped during the root LP: no bound but the trivial one
    offer_warm_start();
    stopped_outcome(-kInf);
    return out;
  }
  if (model.solver()->isProvenPrimalInfeasible()) {
    out.status = Status::Infeasible;
    return out;
  }
  if (!model.solver()->isProvenOptimal()) {
    out.error = "CBC could not solve the root LP relaxation";
    return out;
  }
  out.lp_bound = model.solver()->getObjValue();

  offer_warm_start();

  // Out of time (or interrupted) already after the root LP: do not start
  // branch-and-bound; the warm start, if any, is the incumbent and the root
  // LP the bound.
  if (settings.stop->stop_requested()) {
    stopped_outcome(out.lp_bound);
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
  // they check the maximum time, though, and the LPs inside them poll the
  // token (ClpStopHandler). So a watchdog turns an interrupt into "time is
  // up" for CBC. (A double store racing with CBC's reads of the limit:
  // benign on the platforms we build for.)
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
  if (lp_stop.fired.load()) {
    // An LP was cut short: CBC may have pruned its node as infeasible, so
    // neither its status nor its bound can be trusted; the root LP's can.
    stopped_outcome(out.lp_bound);
    return out;
  }
  out.objective = cbc_objective(model);
  out.best_bound = model.getBestPossibleObjValue();
  if (model.bestSolution()) out.values.assign(model.bestSolution(), model.bestSolution() + model.getNumCols());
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
