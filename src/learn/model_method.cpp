#include "learn/model_method.h"

#include "core/errors.h"
#include "learn/torch_plugin.h"

namespace nctd::learn {

engine::MethodInfo model_method(std::function<engine::MethodOutcome(const engine::MethodContext&)> runner) {
  engine::MethodInfo m;
  m.name = "model";
  m.summary =
      "the paper's learned dispatcher (Algorithm 1): a trained policy (--model, from nctd train) decodes greedily,\n"
      "             Algorithm 3 repairs the vehicle number, then sampling + repair until feasible (--max-iterations, "
      "default 100)";
  m.default_time_limit_s = 10;
  m.options = {"model", "time-limit", "max-iterations", "seed", "polish", "threads", "neighbours"};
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

}  // namespace nctd::learn
