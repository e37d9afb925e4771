#include "learn/torch/checkpoint.h"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "core/errors.h"
#include "io/files.h"
#include "learn/features.h"

namespace nctd::learn {

nlohmann::json policy_config_json(const PolicyConfig& c) {
  return {{"d_h", c.d_h},
          {"layers", c.layers},
          {"heads", c.heads},
          {"ff_hidden", c.ff_hidden},
          {"inc_width", c.inc_width},
          {"inc_all", c.inc_all},
          {"state_width", c.state_width},
          {"clip", c.clip}};
}

PolicyConfig policy_config_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("policy", "an object expected");
  PolicyConfig c;
  auto integer = [&](const char* key, int lo, int hi) {
    const std::string field = std::string("policy.") + key;
    if (!j.contains(key) || !j[key].is_number_integer()) throw InputError(field, "an integer expected");
    const auto v = j[key].get<int64_t>();
    if (v < lo || v > hi)
      throw InputError(field, std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(v);
  };
  c.d_h = integer("d_h", 1, 4096);
  c.layers = integer("layers", 0, 64);
  c.heads = integer("heads", 1, 256);
  c.ff_hidden = integer("ff_hidden", 1, 65536);
  c.inc_width = integer("inc_width", 1, 5000);
  // Absent in models made before issue 33: the paper's rows and state.
  if (j.contains("inc_all")) {
    if (!j["inc_all"].is_boolean()) throw InputError("policy.inc_all", "true or false expected");
    c.inc_all = j["inc_all"].get<bool>();
  }
  if (j.contains("state_width"))
    c.state_width = integer("state_width", DecodeContext::kPaperSize, DecodeContext::kSize);
  if (c.state_width != DecodeContext::kPaperSize && c.state_width != DecodeContext::kSize)
    throw InputError("policy.state_width", "must be " + std::to_string(DecodeContext::kPaperSize) +
                                               " (the paper's) or " + std::to_string(DecodeContext::kSize) +
                                               " (fleet-aware)");
  if (!j.contains("clip") || !j["clip"].is_number() || !(j["clip"].get<double>() > 0))
    throw InputError("policy.clip", "a positive number expected");
  c.clip = j["clip"].get<double>();
  if (c.d_h % c.heads != 0) throw InputError("policy.d_h", "must be a multiple of policy.heads");
  return c;
}

uint32_t weights_crc32(Policy& policy) {
  // zlib's CRC-32 (zlib is loaded with LibTorch anyway): it catches any burst of flipped bytes up to 32 bits
  // and all but 2^-32 of the others; damage, not tampering, is the threat (a signature would need a key).
  uLong crc = crc32(0L, Z_NULL, 0);
  auto add = [&](const void* data, size_t n) { crc = crc32_z(crc, static_cast<const Bytef*>(data), n); };
  auto tensor = [&](const std::string& name, const torch::Tensor& t) {
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    const std::string type = c10::toString(c.scalar_type());
    add(name.data(), name.size());
    add(type.data(), type.size());
    for (const int64_t d : c.sizes()) add(&d, sizeof d);
    add(c.data_ptr(), c.nbytes());
  };
  for (const auto& p : policy->named_parameters(true)) tensor(p.key(), p.value());
  for (const auto& b : policy->named_buffers(true)) tensor(b.key(), b.value());
  return static_cast<uint32_t>(crc);
}

namespace {

// The meta key of a training checkpoint's optimiser-state checksum (issue 31, item 21: last.pt resumes a run).
constexpr const char* kOptimizerChecksumKey = "optimizer_crc32";

// CRC-32 over the optimiser's state, parameter by parameter in the order of its groups: the parameter's index,
// then for Adam (the one optimiser nctd trains with) its step count and moment tensors (dtype, shape, bytes);
// nullopt for another optimiser's state, which is then not checked.
std::optional<uint32_t> optimizer_crc32(const torch::optim::Optimizer& optimizer) {
  uLong crc = crc32(0L, Z_NULL, 0);
  auto add = [&](const void* data, size_t n) { crc = crc32_z(crc, static_cast<const Bytef*>(data), n); };
  auto tensor = [&](const torch::Tensor& t) {
    const bool defined = t.defined();
    add(&defined, sizeof defined);
    if (!defined) return;
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    const std::string type = c10::toString(c.scalar_type());
    add(type.data(), type.size());
    for (const int64_t d : c.sizes()) add(&d, sizeof d);
    add(c.data_ptr(), c.nbytes());
  };
  int64_t index = 0;
  for (const auto& group : optimizer.param_groups())
    for (const torch::Tensor& p : group.params()) {
      add(&index, sizeof index);
      ++index;
      const auto it = optimizer.state().find(c10::guts::to_string(p.unsafeGetTensorImpl()));
      if (it == optimizer.state().end()) continue;  // no step taken yet for this parameter
      const auto* adam = dynamic_cast<const torch::optim::AdamParamState*>(it->second.get());
      if (!adam) return std::nullopt;
      const int64_t step = adam->step();
      add(&step, sizeof step);
      tensor(adam->exp_avg());
      tensor(adam->exp_avg_sq());
      tensor(adam->max_exp_avg_sq());
    }
  return static_cast<uint32_t>(crc);
}

// InputError naming the file when meta[key] is present and is not `got`.
void check_crc32(const nlohmann::json& meta, const char* key, uint32_t got, const std::string& path, const char* what) {
  if (!meta.contains(key)) return;
  const nlohmann::json& want = meta[key];
  if (!want.is_number_unsigned() || want.get<uint64_t>() > 0xFFFFFFFFu)
    throw InputError(path, std::string("meta.") + key + ": a CRC-32 (0 .. 4294967295) expected");
  if (got != want.get<uint64_t>()) {
    char text[96];
    std::snprintf(text, sizeof text, "CRC-32 %08x, recorded %08x", got, static_cast<unsigned>(want.get<uint64_t>()));
    throw InputError(path, std::string(what) + " do not match their checksum (" + text +
                               "): the file is damaged; use another copy or retrain");
  }
}

}  // namespace

void save_model(const std::string& path, Policy& policy, nlohmann::json meta,
                const torch::optim::Optimizer* optimizer) {
  meta["policy"] = policy_config_json(policy->config());
  meta[kWeightsChecksumKey] = weights_crc32(policy);
  meta.erase(kOptimizerChecksumKey);
  if (optimizer)
    if (const std::optional<uint32_t> crc = optimizer_crc32(*optimizer)) meta[kOptimizerChecksumKey] = *crc;
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string(kModelFormat)));
  archive.write("meta", c10::IValue(meta.dump()));
  torch::serialize::OutputArchive weights;
  policy->save(weights);
  archive.write("policy", weights);
  if (optimizer) {
    torch::serialize::OutputArchive state;
    optimizer->save(state);
    archive.write("optimizer", state);
  }
  io::StagedFile staged(path);
  try {
    archive.save_to(staged.temp_path());
  } catch (const c10::Error& e) {  // a full disk, a lost directory: the old file stays as it was
    throw InputError(path, "cannot write the model (" + std::string(e.what_without_backtrace()) + ")");
  }
  staged.commit();
}

namespace {

torch::serialize::InputArchive open_archive(const std::string& path, torch::Device device) {
  io::read_text_file(path);  // the project's checks: a regular file, readable, within the size cap
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path, device);
  } catch (const c10::Error& e) {
    throw InputError(path, "not a model file (" + std::string(e.what_without_backtrace()) + ")");
  }
  c10::IValue format;
  if (!archive.try_read("format", format) || !format.isString() || format.toStringRef() != kModelFormat)
    throw InputError(path, std::string("not a model file of format ") + kModelFormat);
  return archive;
}

}  // namespace

LoadedModel load_model(const std::string& path, torch::Device device) {
  torch::serialize::InputArchive archive = open_archive(path, device);
  LoadedModel m;
  c10::IValue meta;
  if (!archive.try_read("meta", meta) || !meta.isString()) throw InputError(path, "the model file has no meta");
  try {
    m.meta = nlohmann::json::parse(meta.toStringRef());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("meta: ") + e.what());
  }
  PolicyConfig config;
  try {
    config = policy_config_from_json(m.meta.contains("policy") ? m.meta["policy"] : nlohmann::json());
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
  // The configuration is read before any weight: each field is bounded, their product is not (d_h 4096, 64
  // layers, ff_hidden 65536 would be 154 GB of weights to allocate). Weights the file cannot hold are refused
  // before the policy is built (issue 31, item 13: the model method's loading).
  {
    const double d = config.d_h, ff = config.ff_hidden;
    const double floats = config.layers * (4 * d * d + 2 * d * ff) + 6 * d * d +
                          (static_cast<double>(config.input_width()) + config.context_width()) * d;
    std::error_code ec;
    const double bytes = static_cast<double>(std::filesystem::file_size(path, ec));
    if (!ec && 4 * floats > bytes) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "the configuration (policy.d_h %d, layers %d, ff_hidden %d) has at least %.0f MB of weights, the "
                    "file holds %.1f MB",
                    config.d_h, config.layers, config.ff_hidden, 4 * floats / 1e6, bytes / 1e6);
      throw InputError(path, std::string(text) + ": not the file's own configuration (damaged?)");
    }
  }
  m.policy = Policy(config);
  torch::serialize::InputArchive weights;
  try {
    archive.read("policy", weights);
    m.policy->load(weights);
  } catch (const c10::Error& e) {
    throw InputError(path, "weights do not match the configuration (" + std::string(e.what_without_backtrace()) + ")");
  }
  // Bytes flipped inside a tensor still load (LibTorch checks no sum): the policy then decodes nonsense
  // (issue 31: exit 4 no_solution). Files from before the checksum have none and load unchecked.
  if (m.meta.contains(kWeightsChecksumKey))
    check_crc32(m.meta, kWeightsChecksumKey, weights_crc32(m.policy), path, "the weights");
  m.policy->to(device);
  return m;
}

void load_optimizer(const std::string& path, torch::optim::Optimizer& optimizer, torch::Device device) {
  torch::serialize::InputArchive archive = open_archive(path, device);
  torch::serialize::InputArchive state;
  if (!archive.try_read("optimizer", state)) throw InputError(path, "holds no optimiser state (not a checkpoint)");
  try {
    optimizer.load(state);
  } catch (const c10::Error& e) {
    throw InputError(path,
                     "the optimiser state does not fit the model (" + std::string(e.what_without_backtrace()) + ")");
  }
  // Issue 31, item 21: flipped bytes in Adam's moments would resume a run from damaged state, unseen. Checkpoints
  // from before the checksum have none and resume unchecked.
  c10::IValue meta;
  if (archive.try_read("meta", meta) && meta.isString()) {
    nlohmann::json m;
    try {
      m = nlohmann::json::parse(meta.toStringRef());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path, std::string("meta: ") + e.what());
    }
    if (m.contains(kOptimizerChecksumKey)) {
      const std::optional<uint32_t> got = optimizer_crc32(optimizer);
      if (!got) throw InputError(path, "records an optimiser-state checksum, but the optimiser is not Adam");
      check_crc32(m, kOptimizerChecksumKey, *got, path, "the optimiser state (Adam's moments)");
    }
  }
}

void check_model_features(const nlohmann::json& meta, const std::string& path) {
  const std::string features = meta.value("features", std::string("nctd-features/1"));
  if (features != kFeaturesVersion)
    throw InputError(path, "the model reads features " + features + ", this nctd computes " + kFeaturesVersion +
                               "; retrain it with this nctd");
}

torch::Device default_device() { return torch::cuda::is_available() ? torch::kCUDA : torch::kCPU; }

std::string device_name(const torch::Device& device) { return device.is_cuda() ? "cuda" : "cpu"; }

}  // namespace nctd::learn
