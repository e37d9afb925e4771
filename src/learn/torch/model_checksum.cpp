#include "learn/torch/model_checksum.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/errors.h"
#include "learn/torch/checkpoint.h"

namespace nctd::learn {

namespace {

// Every parameter and buffer of `a` equals `b`'s, name, dtype, shape and bytes; "" or what differs.
std::string weights_difference(Policy& a, Policy& b) {
  auto differ = [](const torch::OrderedDict<std::string, torch::Tensor>& x,
                   const torch::OrderedDict<std::string, torch::Tensor>& y) -> std::string {
    if (x.size() != y.size()) return std::to_string(x.size()) + " tensors against " + std::to_string(y.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const torch::Tensor s = x[i].value().detach().to(torch::kCPU).contiguous();
      const torch::Tensor t = y[i].value().detach().to(torch::kCPU).contiguous();
      if (x[i].key() != y[i].key()) return "tensor " + x[i].key() + " against " + y[i].key();
      if (s.scalar_type() != t.scalar_type() || s.sizes() != t.sizes() || s.nbytes() != t.nbytes() ||
          std::memcmp(s.data_ptr(), t.data_ptr(), s.nbytes()) != 0)
        return "tensor " + x[i].key();
    }
    return "";
  };
  std::string d = differ(a->named_parameters(true), b->named_parameters(true));
  if (d.empty()) d = differ(a->named_buffers(true), b->named_buffers(true));
  return d;
}

// Adam's state of every parameter, bitwise; "" or the first parameter that differs.
std::string optimizer_difference(const torch::optim::Adam& a, const torch::optim::Adam& b) {
  const auto& pa = a.param_groups().at(0).params();
  const auto& pb = b.param_groups().at(0).params();
  if (pa.size() != pb.size()) return "parameter counts";
  auto same = [](const torch::Tensor& s, const torch::Tensor& t) {
    if (s.defined() != t.defined()) return false;
    if (!s.defined()) return true;
    const torch::Tensor x = s.detach().to(torch::kCPU).contiguous(), y = t.detach().to(torch::kCPU).contiguous();
    return x.scalar_type() == y.scalar_type() && x.sizes() == y.sizes() &&
           std::memcmp(x.data_ptr(), y.data_ptr(), x.nbytes()) == 0;
  };
  for (size_t i = 0; i < pa.size(); ++i) {
    const auto sa = a.state().find(c10::guts::to_string(pa[i].unsafeGetTensorImpl()));
    const auto sb = b.state().find(c10::guts::to_string(pb[i].unsafeGetTensorImpl()));
    if ((sa == a.state().end()) != (sb == b.state().end())) return "state of parameter " + std::to_string(i);
    if (sa == a.state().end()) continue;
    const auto& x = static_cast<const torch::optim::AdamParamState&>(*sa->second);
    const auto& y = static_cast<const torch::optim::AdamParamState&>(*sb->second);
    if (x.step() != y.step() || !same(x.exp_avg(), y.exp_avg()) || !same(x.exp_avg_sq(), y.exp_avg_sq()) ||
        !same(x.max_exp_avg_sq(), y.max_exp_avg_sq()))
      return "state of parameter " + std::to_string(i);
  }
  const auto& oa = static_cast<const torch::optim::AdamOptions&>(a.param_groups()[0].options());
  const auto& ob = static_cast<const torch::optim::AdamOptions&>(b.param_groups()[0].options());
  if (!(oa == ob)) return "Adam's options";
  return "";
}

bool has_optimizer_state(const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path, torch::kCPU);
  torch::serialize::InputArchive state;
  return archive.try_read("optimizer", state);
}

}  // namespace

std::string add_model_checksum(const std::string& path) {
  LoadedModel before = load_model(path);  // verifies a recorded checksum
  const bool optimizer = has_optimizer_state(path);
  const bool has_weights_crc = before.meta.contains(kWeightsChecksumKey);
  const bool has_optimizer_crc = before.meta.contains("optimizer_crc32");
  std::unique_ptr<torch::optim::Adam> adam;
  if (optimizer) {
    adam = std::make_unique<torch::optim::Adam>(before.policy->parameters());
    load_optimizer(path, *adam);  // verifies a recorded optimiser checksum
  }
  if (has_weights_crc && (!optimizer || has_optimizer_crc))
    return path + ": checksum verified (" + (optimizer ? "weights and optimiser state" : "weights") + "), unchanged";

  // Saved beside the file (the same directory: the rename below is atomic; a symbolic link stays a link to the
  // file it names), verified, then put in its place.
  std::error_code ec;
  const std::string real = std::filesystem::canonical(path, ec).string();
  if (ec) throw InputError(path, "cannot resolve the file's path (" + ec.message() + ")");
  const std::string temp = real + ".checksum-" + std::to_string(::getpid());
  struct Remove {
    std::string path;
    ~Remove() { std::remove(path.c_str()); }
  } cleanup{temp};
  nlohmann::json meta = before.meta;
  save_model(temp, before.policy, meta, adam.get());
  LoadedModel after = load_model(temp);  // and its new checksum verified
  if (const std::string d = weights_difference(before.policy, after.policy); !d.empty())
    throw InternalError(path + ": the re-saved weights differ from the file's (" + d + "); the file is unchanged");
  nlohmann::json a = before.meta, b = after.meta;
  for (nlohmann::json* m : {&a, &b}) {
    m->erase(kWeightsChecksumKey);
    m->erase("optimizer_crc32");
  }
  if (a != b) throw InternalError(path + ": the re-saved meta differs from the file's; the file is unchanged");
  if (optimizer) {
    torch::optim::Adam reloaded(after.policy->parameters());
    load_optimizer(temp, reloaded);
    if (const std::string d = optimizer_difference(*adam, reloaded); !d.empty())
      throw InternalError(path + ": the re-saved optimiser state differs from the file's (" + d +
                          "); the file is unchanged");
  }
  const auto perms = std::filesystem::status(real, ec).permissions();
  if (!ec) std::filesystem::permissions(temp, perms, ec);
  std::filesystem::rename(temp, real, ec);
  if (ec) throw InputError(path, "cannot replace the file (" + ec.message() + "); it is unchanged");
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08x", after.meta[kWeightsChecksumKey].get<uint32_t>());
  return path + ": checksum added (weights CRC-32 " + crc + (optimizer ? ", and the optimiser state's" : "") +
         "); every tensor verified unchanged";
}

}  // namespace nctd::learn
