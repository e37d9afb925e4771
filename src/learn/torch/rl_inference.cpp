#include "learn/torch/rl_inference.h"

#include <fmt/core.h>

#include "core/errors.h"
#include "learn/features.h"
#include "learn/post_process.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "learn/torch/inference.h"
#include "learn/torch/reinforce.h"

namespace nctd::learn {

namespace {

// Feasible first, then the objective; among infeasible plans the fewer violations.
bool better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible && a.violations.size() != b.violations.size()) return a.violations.size() < b.violations.size();
  return a.objective < b.objective;
}

}  // namespace

RlDecodeResult rl_decode(Policy& policy, const Instance& day, const Objective& objective, const RlDecodeOptions& o) {
  torch::NoGradGuard no_grad;
  std::vector<Solution> decoded;
  if (o.algo == "pomo") {
    decoded = multi_start_greedy(policy, day, o.augmentations);
  } else if (o.samples <= 0) {
    decoded = decode(policy, make_batch({&day}), true);
  } else {
    auto generator = torch::make_generator<torch::CPUGeneratorImpl>(o.seed);
    decoded = decode(policy, make_batch(std::vector<const Instance*>(static_cast<size_t>(o.samples), &day)), false,
                     &generator);
  }
  RlDecodeResult r;
  bool have = false;
  for (const Solution& plan : decoded) {
    ++r.decodings;
    Solution candidate;
    Evaluation e;
    if (o.repair) {
      PostProcessed pp = post_process(day, plan, objective);
      candidate = std::move(pp.plan);
      e = std::move(pp.evaluation);
    } else {
      candidate = plan;
      e = evaluate(day, candidate, objective);
    }
    if (!have || better(e, r.best)) {
      have = true;
      r.best = std::move(e);
      r.best_plan = std::move(candidate);
    }
  }
  if (have && r.best.feasible) r.plan = r.best_plan;
  return r;
}

engine::MethodOutcome run_rl_model(const engine::MethodContext& c, const char* algo_name) {
  const std::string algo = algo_name;
  const std::string path = model_file(c.options.path("model"));
  torch::set_num_threads(static_cast<int>(c.options.integer("threads", 1)));
  LoadedModel model = load_model(path, default_device());
  model.policy->eval();
  check_model_features(model.meta, path);
  engine::MethodOutcome out;
  const std::string trained_as = model.meta.value("algo", std::string("supervised"));
  if (trained_as != algo)
    out.notes.push_back(fmt::format("note: the model was trained as {}, decoded here as {}", trained_as, algo));
  RlDecodeOptions o;
  o.algo = algo;
  o.samples = static_cast<int>(c.options.integer("samples", 0));
  o.repair = c.options.flag("repair");
  const long runs = c.options.integer("runs", 1);
  const bool deterministic = algo == "pomo" || o.samples == 0;
  const long effective_runs = deterministic ? 1 : runs;
  if (deterministic && runs > 1) out.notes.push_back("greedy decoding is deterministic: one run stands for all");
  std::optional<RlDecodeResult> best;
  long run = 0;
  for (; run < effective_runs; ++run) {
    if (run > 0 && c.stop.stop_requested()) break;
    o.seed = c.seed + static_cast<uint64_t>(run);
    RlDecodeResult r = rl_decode(model.policy, c.instance, c.objective, o);
    if (!best || better(r.best, best->best)) best = std::move(r);
    c.stop.after_iteration(best->plan.has_value());
  }
  out.iterations = run;
  out.notes.push_back(fmt::format("{} run{} of {} decoding{} each ({}), {}", run, run == 1 ? "" : "s",
                                  best ? best->decodings : 0, best && best->decodings == 1 ? "" : "s",
                                  algo == "pomo"  ? "greedy from every start x augmentations"
                                  : o.samples > 0 ? "sampled"
                                                  : "greedy",
                                  o.repair ? "each repaired by Algorithm 3" : "as decoded (no repair)"));
  if (best && !best->plan) {
    const Evaluation& e = best->best;
    out.notes.push_back("no feasible plan: the best decoding is infeasible (" +
                        (e.violations.empty() ? std::string("?") : e.violations.front().detail) + ")" +
                        (o.repair ? "" : "; --repair applies Algorithm 3"));
  }
  if (best && best->plan) {
    best->plan->stats["decodings"] = best->decodings;
    out.plan = std::move(best->plan);
    out.status = Status::Feasible;
  } else {
    out.status = Status::NoSolution;
  }
  return out;
}

}  // namespace nctd::learn
