#include "service/models_dir.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "core/errors.h"

namespace nctd::service {

namespace fs = std::filesystem;

namespace {

// The method a model directory's config.json says it is for ("model" without an "algo").
std::string method_of(const fs::path& dir) {
  std::ifstream in(dir / "config.json");
  if (!in) return "model";
  const nlohmann::json config = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (config.is_object() && config.contains("algo") && config["algo"].is_string())
    return config["algo"].get<std::string>();
  return "model";
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

bool plain_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
           c == '.';
  });
}

}  // namespace

std::vector<ModelEntry> list_models(const std::string& dir) {
  std::vector<ModelEntry> out;
  if (dir.empty()) return out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!plain_name(name) || !fs::is_regular_file(it->path() / "best.pt", ec)) continue;
    out.push_back({name, method_of(it->path())});
  }
  std::sort(out.begin(), out.end(), [](const ModelEntry& a, const ModelEntry& b) { return a.name < b.name; });
  return out;
}

std::vector<std::string> models_for(const std::string& dir, const std::string& method) {
  std::vector<std::string> names;
  for (const ModelEntry& m : list_models(dir))
    if (m.method == method) names.push_back(m.name);
  return names;
}

std::string no_models_dir_reason(const std::string& method) {
  return "--method " + method +
         " needs a trained model, and this server has none: start it with nctd serve --models-dir DIR "
         "(a directory of model directories, e.g. the repository's models/)";
}

std::string resolve_model(const std::string& dir, const std::string& name, const std::string& method) {
  if (dir.empty()) throw InputError("method", no_models_dir_reason(method));
  const std::vector<std::string> known = models_for(dir, method);
  if (!plain_name(name))
    throw InputError("options.model", "\"" + name +
                                          "\" is not a model's name: give the name of one of the server's models, "
                                          "not a path (letters, digits, '-', '_', '.'; no '/' and no leading '.'): " +
                                          join(known));
  for (const ModelEntry& m : list_models(dir))
    if (m.name == name) {
      if (m.method != method)
        throw InputError("options.model", "\"" + name + "\" is a model for --method " + m.method + ", not " + method +
                                              " (the server's " + method + " models: " + join(known) + ")");
      return (fs::path(dir) / name).string();
    }
  throw InputError("options.model",
                   "the server has no model \"" + name + "\" (its " + method + " models: " + join(known) + ")");
}

}  // namespace nctd::service
