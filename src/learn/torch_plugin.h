#pragma once
// The LibTorch half of the learned dispatcher as a plugin the nctd binary
// loads only when it is needed (`nctd train`, `nctd solve --method model`).
// Linking LibTorch into nctd itself costs every run about 0.8 s of start-up
// (loading and initialising libtorch_cpu, measured on the project's VM), for
// `nctd check` as much as for training; loaded on demand, the other commands
// start in milliseconds. The plugin (libnctd_torch.so, built beside nctd from
// src/learn/torch/) resolves nctd's own functions from the executable, which
// exports them, so there is one copy of the evaluator, the masks and the
// repair. Tests and benchmarks link the same code statically
// (nctd_learn_torch) and need no plugin.
#include "engine/registry.h"
#include "learn/rl_train_request.h"
#include "learn/train_request.h"

namespace nctd::learn {

// The plugin's one entry point returns this table. kTorchPluginAbi changes
// whenever the table, MethodContext, MethodOutcome or TrainRequest change, so
// a stale plugin is refused rather than called with the wrong layout.
inline constexpr int kTorchPluginAbi = 4;
struct TorchPlugin {
  int abi = kTorchPluginAbi;
  // The layouts the plugin was compiled with: a second guard, for a change
  // that forgot to bump kTorchPluginAbi.
  size_t context_size = sizeof(engine::MethodContext);
  size_t outcome_size = sizeof(engine::MethodOutcome);
  size_t request_size = sizeof(TrainRequest);
  size_t summary_size = sizeof(TrainSummary);
  size_t rl_request_size = sizeof(RlTrainRequest);
  size_t rl_summary_size = sizeof(RlTrainSummary);
  engine::MethodOutcome (*run_model)(const engine::MethodContext&) = nullptr;
  TrainSummary (*train)(const TrainRequest&) = nullptr;
  // The RL baselines (learn/model_method.h, rl_method): algo is "am", "pomo" or "amdkd".
  engine::MethodOutcome (*run_rl_model)(const engine::MethodContext&, const char* algo) = nullptr;
  RlTrainSummary (*train_rl)(const RlTrainRequest&) = nullptr;
  // nctd model-checksum (learn/torch/model_checksum.h): one line saying what was done to the file.
  std::string (*add_model_checksum)(const std::string& path) = nullptr;
};
// The C symbol the plugin exports: const TorchPlugin* nctd_torch_plugin().
inline constexpr const char* kTorchPluginEntry = "nctd_torch_plugin";

// Loads the plugin once: $NCTD_TORCH_PLUGIN when set, else libnctd_torch.so
// beside the running executable. InternalError saying what is missing (the
// file, the entry point, the ABI) when it cannot be used.
const TorchPlugin& torch_plugin();

}  // namespace nctd::learn
