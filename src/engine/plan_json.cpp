#include "engine/plan_json.h"

namespace nctd::engine {

nlohmann::json unassigned_json(const Instance& inst, const std::vector<search::UnassignedUser>& users) {
  nlohmann::json out = nlohmann::json::array();
  for (const search::UnassignedUser& u : users) {
    nlohmann::json hints = nlohmann::json::array();
    for (const search::RelaxationHint& h : u.hints) {
      nlohmann::json hint = {{"kind", h.kind}, {"detail", h.detail}};
      if (h.kind == "window") hint["minutes"] = h.minutes;
      if (h.kind == "pair") hint["partner"] = inst.user_id(h.partner);
      hints.push_back(std::move(hint));
    }
    out.push_back({{"user", inst.user_id(u.user)}, {"reason", u.reason}, {"hints", std::move(hints)}});
  }
  return out;
}

nlohmann::json changes_json(const std::vector<PlanChange>& changes) {
  nlohmann::json out = nlohmann::json::array();
  for (const PlanChange& c : changes) {
    nlohmann::json j = {{"kind", c.kind}, {"user", c.user}};
    if (c.has_from) j["from"] = {{"vehicle", c.from_vehicle}, {"time", c.from_time}};
    if (c.has_to) j["to"] = {{"vehicle", c.to_vehicle}, {"time", c.to_time}};
    j["call"] = c.call;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace nctd::engine
