#include "learn/torch_plugin.h"

#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "core/errors.h"

namespace nctd::learn {

namespace {

std::string plugin_path() {
  if (const char* env = std::getenv("NCTD_TORCH_PLUGIN"); env && *env) return env;
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw InternalError("cannot find the running executable (/proc/self/exe) to locate libnctd_torch.so");
  std::string dir(exe, static_cast<size_t>(n));
  dir.erase(dir.find_last_of('/') + 1);
  return dir + "libnctd_torch.so";
}

const TorchPlugin& load() {
  const std::string path = plugin_path();
  // RTLD_GLOBAL is not needed: the plugin takes nctd's symbols from the
  // executable and keeps LibTorch's to itself.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw InternalError("the learned dispatcher needs its LibTorch plugin " + path + ", which cannot be loaded (" +
                        std::string(dlerror()) + "); build nctd with scripts/build.sh, which makes it");
  using Entry = const TorchPlugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, kTorchPluginEntry));
  if (!entry) throw InternalError(path + " has no entry point " + kTorchPluginEntry);
  const TorchPlugin* plugin = entry();
  const TorchPlugin expected;
  if (!plugin || plugin->abi != kTorchPluginAbi || plugin->context_size != expected.context_size ||
      plugin->outcome_size != expected.outcome_size || plugin->request_size != expected.request_size ||
      plugin->summary_size != expected.summary_size || plugin->rl_request_size != expected.rl_request_size ||
      plugin->rl_summary_size != expected.rl_summary_size || !plugin->run_model || !plugin->train ||
      !plugin->run_rl_model || !plugin->train_rl)
    throw InternalError(path + " was built for another nctd (plugin ABI " + std::to_string(plugin ? plugin->abi : 0) +
                        ", nctd expects " + std::to_string(kTorchPluginAbi) + "); rebuild both");
  return *plugin;  // never unloaded: LibTorch does not support dlclose
}

}  // namespace

const TorchPlugin& torch_plugin() {
  static std::once_flag once;
  static const TorchPlugin* plugin = nullptr;
  std::call_once(once, [] { plugin = &load(); });
  return *plugin;
}

}  // namespace nctd::learn
