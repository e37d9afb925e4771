#pragma once
// The server's model directory (`nctd serve --models-dir DIR`): the trained policies the learned methods
// (model, am, pomo, amdkd) may use over HTTP. A request names a model by its name, the name of a directory
// of DIR holding best.pt ("options": {"model": "maebashi-sim-20-d128"}); the name is never a path (no "/",
// "\", nor a leading "."), so no other file of the host is reachable. Which method a model is for is its
// config.json's "algo" (am, pomo, amdkd), or "model" (the paper's dispatcher) when it has none.
#include <string>
#include <vector>

namespace nctd::service {

struct ModelEntry {
  std::string name;    // the directory's name under the models directory
  std::string method;  // the method it is for
};

// The models of dir, sorted by name; empty when dir is "" or cannot be listed.
std::vector<ModelEntry> list_models(const std::string& dir);
// The names of those for one method.
std::vector<std::string> models_for(const std::string& dir, const std::string& method);

// The path of the model `name` for `method` under dir. InputError("options.model", ...) for a name that is
// not a plain name, a model the directory does not hold (listing those it does), or a model of another
// method; InputError("method", ...) when dir is "" (the server was started without --models-dir).
std::string resolve_model(const std::string& dir, const std::string& name, const std::string& method);

// Why a learned method cannot run on a server without a models directory (for /methods and its 422).
std::string no_models_dir_reason(const std::string& method);

}  // namespace nctd::service
