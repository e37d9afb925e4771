#include "learn/model_method.h"

#include <string>
#include <vector>

#include "core/errors.h"
#include "learn/torch_plugin.h"

namespace nctd::learn {

namespace {
// The options only the learned methods read, declared with them (engine/registry.h, MethodInfo::declares).
const engine::OptionSpec kModelOption{"model", engine::OptionType::Path,
                                      "the trained policy: a model file from nctd train (best.pt) or its run directory",
                                      ""};
const engine::OptionSpec kPolishOption{
    "polish", engine::OptionType::Number, "then this many seconds of search started from the model's plan", "0",
    0,        engine::kMaxOptionSeconds};
const engine::OptionSpec kSamplesOption{
    "samples", engine::OptionType::Integer, "am, amdkd: sampled decodings per run (0: greedy)", "0", 0, 100000};
const engine::OptionSpec kRepairOption{"repair", engine::OptionType::Flag,
                                       "am, pomo, amdkd: apply Algorithm 3 (vehicle-number repair) to each decoding",
                                       ""};
}  // namespace

engine::MethodInfo model_method(std::function<engine::MethodOutcome(const engine::MethodContext&)> runner) {
  engine::MethodInfo m;
  m.name = "model";
  m.summary =
      "the paper's learned dispatcher (Algorithm 1): a trained policy (--model, from nctd train) decodes greedily,\n"
      "             Algorithm 3 repairs the vehicle number, then sampling + repair until feasible (--max-iterations, "
      "default 100)";
  m.default_time_limit_s = 10;
  m.options = {"model", "time-limit", "max-iterations", "seed", "polish", "threads", "neighbours"};
  m.declares = {kModelOption, kPolishOption};
  m.run = [runner = std::move(runner)](const engine::MethodContext& c) {
    if (!c.options.given("model")) throw InputError("--model", "--method model needs a trained model (nctd train)");
    if (c.options.integer("max-iterations", kDefaultModelIterations) < 1)
      throw InputError("--max-iterations", "at least 1 for --method model (iteration 1 is the greedy decoding)");
    return runner(c);
  };
  return m;
}

engine::MethodInfo plugin_model_method() {
  return model_method([](const engine::MethodContext& c) { return torch_plugin().run_model(c); });
}

engine::MethodInfo rl_method(const std::string& algo, RlRunner runner) {
  engine::MethodInfo m;
  m.name = algo;
  if (algo == "am")
    m.summary =
        "the paper's AM baseline (Kool et al. 2019; nctd train --algo am): greedy decoding, or --samples K; best of\n"
        "             --runs; Algorithm 3 only with --repair";
  else if (algo == "pomo")
    m.summary =
        "the paper's POMO baseline (Kwon et al. 2020; nctd train --algo pomo): greedy from every first user x 8\n"
        "             coordinate symmetries, the best; Algorithm 3 only with --repair";
  else
    m.summary =
        "the paper's AMDKD-AM baseline (Bi et al. 2022; nctd train --algo amdkd): decoded as am (greedy or\n"
        "             --samples K, --runs, --repair)";
  m.default_time_limit_s = 60;
  m.options = {"model", "samples", "runs", "repair", "seed", "threads", "time-limit"};
  m.declares = {kModelOption, kSamplesOption, kRepairOption};
  m.run = [algo, runner = std::move(runner)](const engine::MethodContext& c) {
    if (!c.options.given("model"))
      throw InputError("--model", "--method " + algo + " needs a trained model (nctd train --algo " + algo + ")");
    if (algo == "pomo" && c.options.integer("samples", 0) > 0)
      throw InputError("--samples",
                       "pomo decodes greedily from every start x 8 augmentations; --samples is for am "
                       "and amdkd");
    return runner(c, algo.c_str());
  };
  return m;
}

std::vector<engine::MethodInfo> plugin_rl_methods() {
  std::vector<engine::MethodInfo> out;
  for (const char* algo : {"am", "pomo", "amdkd"})
    out.push_back(rl_method(
        algo, [](const engine::MethodContext& c, const char* a) { return torch_plugin().run_rl_model(c, a); }));
  return out;
}

}  // namespace nctd::learn
