#pragma once
// A validator for the SUBSET of JSON Schema that src/service/openapi.cpp uses, for the service's tests: "type"
// (a name or a list of names: object, array, string, number, integer, boolean, null), "required",
// "properties", "items", "enum" and "$ref" to "#/components/..." of the document. Every other keyword
// (oneOf, description, ...) is ignored, so a schema using one is checked less, never wrongly.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace nctd::testing {

inline bool has_type(const nlohmann::json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "number") return v.is_number();
  if (t == "integer")
    return v.is_number_integer() ||
           (v.is_number_float() && v.get<double>() == static_cast<double>(static_cast<long long>(v.get<double>())));
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  return false;
}

// The schema a "$ref" points to ("#/components/schemas/X"), or the schema itself.
inline const nlohmann::json& resolve_ref(const nlohmann::json& schema, const nlohmann::json& doc) {
  if (!schema.is_object() || !schema.contains("$ref")) return schema;
  const std::string ref = schema["$ref"].get<std::string>();
  return resolve_ref(doc.at(nlohmann::json::json_pointer(ref.substr(1))), doc);
}

// What of value breaks schema, one line each (empty: it conforms), under the JSON path `where`.
inline void schema_problems(const nlohmann::json& value, const nlohmann::json& schema_in, const nlohmann::json& doc,
                            const std::string& where, std::vector<std::string>& out) {
  const nlohmann::json& schema = resolve_ref(schema_in, doc);
  if (schema.contains("type")) {
    const nlohmann::json& t = schema["type"];
    bool ok = false;
    if (t.is_string()) ok = has_type(value, t.get<std::string>());
    for (const auto& each : t.is_array() ? t : nlohmann::json::array())
      ok = ok || has_type(value, each.get<std::string>());
    if (!ok) {
      out.push_back(where + ": expected type " + t.dump() + ", got " + value.dump().substr(0, 80));
      return;
    }
  }
  if (schema.contains("enum")) {
    bool found = false;
    for (const auto& e : schema["enum"]) found = found || e == value;
    if (!found) out.push_back(where + ": " + value.dump() + " is not one of " + schema["enum"].dump());
  }
  if (value.is_object()) {
    for (const auto& key : schema.value("required", nlohmann::json::array()))
      if (!value.contains(key.get<std::string>()))
        out.push_back(where + ": required property " + key.dump() + " missing");
    if (schema.contains("properties"))
      for (const auto& [key, sub] : schema["properties"].items())
        if (value.contains(key)) schema_problems(value[key], sub, doc, where + "." + key, out);
  }
  if (value.is_array() && schema.contains("items"))
    for (size_t i = 0; i < value.size(); ++i)
      schema_problems(value[i], schema["items"], doc, where + "[" + std::to_string(i) + "]", out);
}

inline std::vector<std::string> schema_problems(const nlohmann::json& value, const nlohmann::json& schema,
                                                const nlohmann::json& doc) {
  std::vector<std::string> out;
  schema_problems(value, schema, doc, "$", out);
  return out;
}

}  // namespace nctd::testing
