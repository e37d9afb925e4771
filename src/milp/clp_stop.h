#pragma once
// Internal to milp/ (COIN headers): stops Clp through a StopToken.
#include <ClpEventHandler.hpp>
#include <atomic>

#include "core/stop.h"

namespace nctd::milp {

// Stops Clp between simplex iterations once the token trips. CBC checks its
// time limit only between its own steps, and one step (an LP re-solve after a
// cut pass, a heuristic's LP) can take seconds at N = 50; every LP of the run
// goes through a clone of the solver below, and Clp clones its handler with
// it, so each of them polls the token. An LP stopped this way is not solved,
// and CBC may then take its node as infeasible: run_cbc trusts no status or
// bound that CBC derives after the first such stop (`fired`).
class ClpStopHandler : public ClpEventHandler {
 public:
  struct Flags {
    std::atomic<bool> fired{false};  // an LP was cut short
  };
  ClpStopHandler(StopToken* stop, Flags* flags) : stop_(stop), flags_(flags) {}
  ClpEventHandler* clone() const override { return new ClpStopHandler(*this); }
  int event(Event which) override {
    if (which != endOfIteration || !stop_->stop_requested()) return -1;  // -1: carry on
    flags_->fired.store(true);
    return 0;  // 0: Clp stops with status 5 (stopped by an event)
  }

 private:
  StopToken* stop_;
  Flags* flags_;
};

}  // namespace nctd::milp
