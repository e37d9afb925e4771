#pragma once
// The pieces every endpoint reads its body with (service/handlers.cpp, service/transfer.cpp): the reply of a
// JSON document, a request envelope whose unknown keys are errors, and a day, a plan and weights given
// inline, with their errors' paths prefixed by where they sit in the envelope.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"
#include "io/json_fields.h"
#include "service/handlers.h"

namespace nctd::service::detail {

Reply json_reply(const nlohmann::json& j, int status = 200);

// The fields of a request envelope; unknown keys are an error, as everywhere.
struct Envelope {
  const nlohmann::json& j;
  io::ObjectReader reader;
  Envelope(const nlohmann::json& body, std::initializer_list<std::string_view> keys)
      : j(body), reader(body, "", keys) {}
  const nlohmann::json& require(const char* key) const { return reader.require(key); }
  const nlohmann::json* find(const char* key) const { return reader.find(key); }
};

// A day given inline, built with the SPEC §1 default provider; errors under `where`. Its name and size go to
// log (for the access log).
Instance read_day(const nlohmann::json& doc, const std::string& where, Reply& log);
Solution read_plan(const nlohmann::json& doc, const Instance& day, const std::string& where);
// "weights": {"travel": 1, "stay": 0}: over the day's own (SPEC §8), as --weights does.
Weights read_weights(const Envelope& env, const Instance& day);

}  // namespace nctd::service::detail
