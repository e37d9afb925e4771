#include "learn/torch/inference.h"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>

#include "core/errors.h"
#include "learn/features.h"
#include "learn/model_method.h"
#include "learn/post_process.h"
#include "learn/torch/checkpoint.h"
#include "learn/torch/decoding.h"
#include "search/search.h"

namespace nctd::learn {

std::string model_file(const std::string& given) {
  std::error_code ec;
  if (!std::filesystem::is_directory(given, ec)) return given;
  const std::string best = given + "/best.pt";
  if (!std::filesystem::exists(best, ec))
    throw InputError("--model", given + " holds no best.pt: not a training run directory, or no epoch has finished");
  return best;
}

namespace {

std::vector<int> trained_sizes(const nlohmann::json& meta) {
  std::vector<int> sizes;
  if (meta.contains("trained_users") && meta["trained_users"].is_array())
    for (const auto& n : meta["trained_users"])
      if (n.is_number_integer()) sizes.push_back(n.get<int>());
  return sizes;
}

}  // namespace

Algorithm1Result algorithm1(Policy& policy, const Instance& day, const Objective& objective, long max_iterations,
                            uint64_t seed, StopToken& stop) {
  const DayBatch batch = make_batch({&day});
  auto generator = torch::make_generator<torch::CPUGeneratorImpl>(seed);
  Algorithm1Result r;
  // The greedy iteration completes under any time limit (a plan at once, whatever the budget), but an interrupt stops
  // it between two steps (issue 31, item 13: 43 s at N = 5000); the samples only as the budget allows, each polled.
  while (r.iterations == 0 || (r.iterations < max_iterations && !stop.stop_requested())) {
    const bool greedy = r.iterations == 0;
    const std::vector<Solution> decoded =
        decode(policy, batch, greedy, greedy ? nullptr : &generator, greedy ? interrupt_only(stop) : any_stop(stop));
    if (decoded.empty()) {  // stopped mid-decoding: nothing to post-process
      r.cut_short = true;
      break;
    }
    const PostProcessed pp = post_process(day, decoded.front(), objective);
    ++r.iterations;
    if (greedy) {
      r.greedy_feasible = pp.feasible() && !pp.repaired;
      r.greedy_outcome = describe(day, pp);
    }
    if (pp.feasible()) r.plan = pp.plan;
    if (stop.after_iteration(pp.feasible()) || pp.feasible()) break;
  }
  return r;
}

engine::MethodOutcome run_model(const engine::MethodContext& c) {
  const std::string path = model_file(c.options.path("model"));
  torch::set_num_threads(static_cast<int>(c.options.integer("threads", 1)));
  const torch::Device device = default_device();
  LoadedModel model = load_model(path, device);
  model.policy->eval();
  check_model_features(model.meta, path);
  engine::MethodOutcome out;
  const int n = c.instance.num_users();
  const std::vector<int> sizes = trained_sizes(model.meta);
  if (!sizes.empty() && std::find(sizes.begin(), sizes.end(), n) == sizes.end())
    out.notes.push_back(
        fmt::format("warning: the model was trained on days of N = {}, this day has N = {}; it runs "
                    "(the attention model is size-agnostic) but was not validated at this size",
                    fmt::join(sizes, "/"), n));
  if (!model.policy->config().inc_all && n > model.policy->config().inc_width)
    out.notes.push_back(
        fmt::format("the model reads the incompatibility rows of {} users, this day has {}: the rest "
                    "are enforced by the masks but unseen by the network",
                    model.policy->config().inc_width, n));

  const Algorithm1Result a1 = algorithm1(model.policy, c.instance, c.objective,
                                         c.options.integer("max-iterations", kDefaultModelIterations), c.seed, c.stop);
  std::optional<Solution> found = a1.plan;
  const long iterations = a1.iterations;
  const bool greedy_feasible = a1.greedy_feasible;
  out.iterations = iterations;
  if (a1.iterations == 0)
    out.notes.push_back("interrupted during the greedy decoding (iteration 1): no plan");
  else
    out.notes.push_back("iteration 1 (greedy): " + a1.greedy_outcome);
  if (!found)
    out.notes.push_back(
        fmt::format("no feasible plan after {} iteration{} of Algorithm 1", iterations, iterations == 1 ? "" : "s"));

  const double polish = c.options.number("polish", 0);
  if (polish > 0 && !c.stop.stop_requested()) {
    search::SearchOptions opt;
    opt.seed = c.seed;
    opt.objective = c.objective;
    opt.initial = found;
    opt.neighbours = static_cast<int>(c.options.integer("neighbours", opt.neighbours));
    opt.on_progress = c.progress;
    StopLimits limits;
    limits.time_limit_s = polish;
    StopToken polish_stop(limits, c.stop.interrupt());
    const double before = found ? evaluate(c.instance, *found, c.objective).objective : 0;
    search::SearchResult r = search::solve_search(c.instance, opt, polish_stop);
    if (r.best) {
      const double after = evaluate(c.instance, *r.best, c.objective).objective;
      out.notes.push_back(found ? fmt::format("polish: {} s of search from the model's plan, {} iterations, objective "
                                              "{:.4f} -> {:.4f}",
                                              polish, r.iterations, before, after)
                                : fmt::format("polish: the model found no feasible plan; {} s of search from its own "
                                              "start found one ({:.4f})",
                                              polish, after));
      if (found) found->stats["model_objective"] = before;
      const auto stats = found ? found->stats : std::map<std::string, double>{};
      found = std::move(r.best);
      found->stats = stats;
      found->stats["polish_iterations"] = static_cast<double>(r.iterations);
    }
    c.stop.stop_requested();  // an interrupt during the polish marks the run interrupted
  }
  if (found) {
    found->stats["greedy_feasible"] = greedy_feasible ? 1 : 0;
    found->stats["algorithm1_iterations"] = static_cast<double>(iterations);
    found->stats["model_d_h"] = model.policy->config().d_h;  // for the embedding-width table
  }
  out.status = found ? Status::Feasible : Status::NoSolution;
  out.plan = std::move(found);
  return out;
}

}  // namespace nctd::learn
