#pragma once
// POST /import and POST /export: `nctd import` (a roster) and `nctd export` over HTTP, with the files as JSON
// strings, since the service reads and writes no file of its host.
//
//   POST /import  {"roster": CSV text, "fleet": CSV text, "facility": "LAT,LNG" (or "X,Y")
//                  [, "pairs": CSV text, "name", "direction": "pickup"|"dropoff", "date": "YYYY-MM-DD",
//                  "strict": bool]}
//                 -> the day (nctd-instance/1), as `nctd import` writes it; the texts are UTF-8 (JSON's own),
//                 and are named roster.csv, fleet.csv and pairs.csv in the messages (the day's name defaults
//                 to "roster", as the file's stem would).
//   POST /export  {"instance", "format": "geojson"|"csv"|"vroom"|"vrplib"[, "plan", "weights", "lossy"]}
//                 -> geojson, csv: the plan (required) scored and rendered (application/geo+json, text/csv);
//                 vroom, vrplib: the day itself (no plan; application/json, text/plain), refused naming what
//                 the format cannot hold unless "lossy": true.
// Errors are thrown (the caller's reply says them, with their paths).
#include <nlohmann/json.hpp>

#include "service/handlers.h"

namespace nctd::service {

Reply import_reply(const nlohmann::json& body);
Reply export_reply(const nlohmann::json& body, Reply log);

}  // namespace nctd::service
