#include "learn/torch/rl_inference.h"

#include <fmt/core.h>

#include <algorithm>

#include "core/errors.h"
#include "learn/features.h"
#include "learn/post_process.h"
#include "learn/rl_support.h"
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

namespace {

// `count` copies of a one-day batch (the features computed once).
DayBatch copies(const DayBatch& one, size_t count) {
  DayBatch b;
  b.days.assign(count, one.days.front());
  b.features.assign(count, one.features.front());
  return b;
}

}  // namespace

RlDecodeResult rl_decode(Policy& policy, const Instance& day, const Objective& objective, const RlDecodeOptions& o) {
  torch::NoGradGuard no_grad;
  const int64_t nodes = day.num_users() + 1;
  const size_t chunk = static_cast<size_t>(std::max<int64_t>(1, kChunkCells / (nodes * nodes)));
  const DayBatch one = make_batch({&day});
  RlDecodeResult r;
  bool have = false;
  auto score = [&](const std::vector<Solution>& decoded) {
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
  };
  // The first chunk completes under a time limit (an interrupt stops it); each later one is checked before it
  // starts and polled at every step. True when the chunk was decoded.
  bool first = true;
  auto check = [&]() -> StopCheck {
    if (!o.stop) return {};
    return first && o.first_completes ? interrupt_only(*o.stop) : any_stop(*o.stop);
  };
  auto stopped_before = [&] { return o.stop && !(first && o.first_completes) && o.stop->stop_requested(); };
  auto run = [&](const std::vector<Solution>& decoded, size_t wanted) {
    first = false;
    if (decoded.size() != wanted) {
      r.cut_short = true;
      return false;
    }
    score(decoded);
    return true;
  };
  if (o.algo == "pomo") {
    if (o.augmentations < 1 || o.augmentations > kAugmentations)
      throw InputError("augmentations", "1.." + std::to_string(kAugmentations));
    const std::vector<int> starts = possible_starts(day);
    for (int k = 0; k < o.augmentations && !r.cut_short; ++k)
      for (size_t at = 0; at < starts.size(); at += chunk) {
        if (stopped_before()) {
          r.cut_short = true;
          break;
        }
        const std::vector<int> first_users(
            starts.begin() + static_cast<std::ptrdiff_t>(at),
            starts.begin() + static_cast<std::ptrdiff_t>(std::min(starts.size(), at + chunk)));
        const Rollout ro =
            rollout(policy, augmented_batch(copies(one, first_users.size()), k), true, nullptr, &first_users, check());
        if (!run(ro.plans, first_users.size())) break;
      }
  } else if (o.samples <= 0) {
    run(decode(policy, one, true, nullptr, check()), 1);
  } else {
    auto generator = torch::make_generator<torch::CPUGeneratorImpl>(o.seed);
    for (size_t done = 0; done < static_cast<size_t>(o.samples);) {
      if (stopped_before()) {
        r.cut_short = true;
        break;
      }
      const size_t n = std::min(chunk, static_cast<size_t>(o.samples) - done);
      if (!run(decode(policy, copies(one, n), false, &generator, check()), n)) break;
      done += n;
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
    o.stop = &c.stop;
    o.first_completes = run == 0;
    RlDecodeResult r = rl_decode(model.policy, c.instance, c.objective, o);
    const bool cut = r.cut_short;
    if (r.decodings > 0 && (!best || better(r.best, best->best))) best = std::move(r);
    if (best) c.stop.after_iteration(best->plan.has_value());
    if (cut) {
      out.notes.push_back(fmt::format("stopped during run {}: its decodings so far count", run + 1));
      ++run;
      break;
    }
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
