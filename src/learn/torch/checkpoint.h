#pragma once
// Model files, "nctd-model/1": one LibTorch archive holding the format name,
// a JSON text (the policy's configuration under "policy", and whatever the
// writer adds: training settings, epoch, figures) and the weights; a
// training checkpoint also holds the optimiser's state. Written to a
// temporary file and renamed, so a reader never sees half a file. The meta
// records a CRC-32 of the weights (kWeightsChecksumKey), checked on load
// (issue 31); files written before it have none and load unchecked.
#include <torch/torch.h>

#include <nlohmann/json.hpp>
#include <string>

#include "learn/torch/policy.h"

namespace nctd::learn {

inline constexpr const char* kModelFormat = "nctd-model/1";

inline constexpr const char* kWeightsChecksumKey = "weights_crc32";

// CRC-32 over every parameter and buffer of the policy, in order: name, dtype, shape and bytes.
uint32_t weights_crc32(Policy& policy);

nlohmann::json policy_config_json(const PolicyConfig& config);
// InputError naming "policy.<field>" for a missing or bad value.
PolicyConfig policy_config_from_json(const nlohmann::json& j);

// meta["policy"] is set from the policy's configuration.
void save_model(const std::string& path, Policy& policy, nlohmann::json meta,
                const torch::optim::Optimizer* optimizer = nullptr);

struct LoadedModel {
  Policy policy{nullptr};
  nlohmann::json meta;
};
// The model on device. InputError naming the file when it is not a model
// file of this format (or its configuration is bad, or its weights do not
// match their recorded checksum).
LoadedModel load_model(const std::string& path, torch::Device device = torch::kCPU);
// The optimiser's state from a training checkpoint (its parameters must be
// the loaded policy's). InputError when the file holds none.
void load_optimizer(const std::string& path, torch::optim::Optimizer& optimizer, torch::Device device = torch::kCPU);

// InputError naming the file when the model reads other features than this
// nctd computes (files from before the version was recorded: the first one).
void check_model_features(const nlohmann::json& meta, const std::string& path);

// CUDA when this LibTorch has it and a GPU is present, else the CPU.
torch::Device default_device();
std::string device_name(const torch::Device& device);

}  // namespace nctd::learn
