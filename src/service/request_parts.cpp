#include "service/request_parts.h"

#include "core/errors.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_text.h"
#include "io/solution_json.h"
#include "io/weights_json.h"

namespace nctd::service::detail {

using nlohmann::json;

Reply json_reply(const json& j, int status) {
  Reply r;
  r.status = status;
  r.body = io::dump_json(j, 2) + "\n";  // (messages may echo bytes of the request)
  return r;
}

Instance read_day(const json& doc, const std::string& where, Reply& log) {
  try {
    InstanceSpec spec = io::parse_instance(doc);
    log.instance = spec.name;
    log.users = static_cast<int>(spec.users.size());
    return io::build_instance(std::move(spec));
  } catch (const InputError& e) {
    throw InputError(where.empty() ? e.path() : (e.path().empty() ? where : where + "." + e.path()),
                     std::string(e.what()).substr(e.path().empty() ? 0 : e.path().size() + 2));
  }
}

Solution read_plan(const json& doc, const Instance& day, const std::string& where) {
  try {
    return io::parse_solution(doc, day);
  } catch (const InputError& e) {
    throw InputError(e.path().empty() ? where : where + "." + e.path(),
                     std::string(e.what()).substr(e.path().empty() ? 0 : e.path().size() + 2));
  }
}

Weights read_weights(const Envelope& env, const Instance& day) {
  Weights weights = Objective::weights_of(day.params());
  if (const json* w = env.find("weights")) {
    weights = io::read_weights(io::ObjectReader(*w, "weights", io::weight_keys(io::WeightKeys::Names)),
                               io::WeightKeys::Names, weights);
  }
  return weights;
}

}  // namespace nctd::service::detail
