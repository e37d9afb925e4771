#pragma once
// The learned dispatcher as an engine method, "model" (paper Algorithm 1):
// greedy decoding of a trained policy, Algorithm 3's repair, then sampling +
// repair until the plan is feasible or the iteration cap is reached;
// --polish SECONDS hands the plan to the search as its start. The work is
// LibTorch's (learn/torch/inference.h); this declaration is torch-free so the
// engine and the CLI know the method without loading torch.
#include <functional>
#include <string>
#include <vector>

#include "engine/registry.h"

namespace nctd::learn {

// Iterations of Algorithm 1 when --max-iterations is not given.
inline constexpr long kDefaultModelIterations = 100;

// The method, running `runner` (learn::run_model in-process, or the plugin's).
engine::MethodInfo model_method(std::function<engine::MethodOutcome(const engine::MethodContext&)> runner);
// The method as the nctd binary registers it: the runner loads the torch
// plugin on first use (learn/torch_plugin.h).
engine::MethodInfo plugin_model_method();

// The paper's RL baselines (issue 12; learn/torch/rl_inference.h): "am",
// "pomo" and "amdkd", each running runner(context, its name).
using RlRunner = std::function<engine::MethodOutcome(const engine::MethodContext&, const char* algo)>;
engine::MethodInfo rl_method(const std::string& algo, RlRunner runner);
// The three as the nctd binary registers them (through the torch plugin).
std::vector<engine::MethodInfo> plugin_rl_methods();

}  // namespace nctd::learn
