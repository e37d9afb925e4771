// The torch plugin's entry point (learn/torch_plugin.h): only in
// libnctd_torch.so, which the nctd binary loads on demand.
#include "learn/torch/inference.h"
#include "learn/torch/model_checksum.h"
#include "learn/torch/rl_inference.h"
#include "learn/torch/rl_training.h"
#include "learn/torch/training.h"
#include "learn/torch_plugin.h"

extern "C" __attribute__((visibility("default"))) const nctd::learn::TorchPlugin* nctd_torch_plugin() {
  static const nctd::learn::TorchPlugin plugin = [] {
    nctd::learn::TorchPlugin p;  // abi and layout sizes as this file was compiled
    p.run_model = &nctd::learn::run_model;
    p.train = &nctd::learn::train;
    p.run_rl_model = &nctd::learn::run_rl_model;
    p.train_rl = &nctd::learn::train_rl;
    p.add_model_checksum = &nctd::learn::add_model_checksum;
    return p;
  }();
  return &plugin;
}
