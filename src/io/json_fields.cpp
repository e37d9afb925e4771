#include "io/json_fields.h"

#include <climits>
#include <cmath>

#include "core/clock.h"
#include "core/errors.h"

namespace nctd::io {

using nlohmann::json;

std::string path_key(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string path_index(const std::string& parent, size_t index) { return parent + "[" + std::to_string(index) + "]"; }

std::string describe(const json& value) {
  if (value.is_string()) {
    std::string s = value.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "string \"" + s + "\"";
  }
  if (value.is_number()) return "number " + value.dump();
  if (value.is_array()) return "array of " + std::to_string(value.size());
  return value.type_name();
}

void check_format(const json& root, std::string_view expected) {
  if (!root.is_object()) throw InputError("", "expected a JSON object, got " + describe(root));
  const std::string want = "\"" + std::string(expected) + "\"";
  auto it = root.find("format");
  if (it == root.end()) throw InputError("format", "required (" + want + ")");
  if (!it->is_string() || it->get<std::string>() != expected)
    throw InputError("format", "expected " + want + ", got " + describe(*it));
}

ObjectReader::ObjectReader(const json& value, std::string path, const std::vector<std::string_view>& known)
    : object_(value), path_(std::move(path)) {
  if (!object_.is_object()) throw InputError(path_, "expected an object, got " + describe(object_));
  for (const auto& [key, unused] : object_.items()) {
    bool ok = false;
    for (std::string_view k : known) ok = ok || k == key;
    if (!ok) {
      std::string allowed;
      for (std::string_view k : known) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
      throw InputError(path_, "unknown key \"" + key + "\" (allowed: " + allowed + ")");
    }
  }
}

const json* ObjectReader::find(std::string_view key) const {
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

const json& ObjectReader::require(std::string_view key) const {
  const json* v = find(key);
  if (!v) throw InputError(path_of(key), "required");
  return *v;
}

double read_number(const json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number, got " + describe(value));
  return value.get<double>();
}

int read_int(const json& value, const std::string& path) {
  if (value.is_number_integer()) {  // signed or unsigned
    if (value.is_number_unsigned() ? value.get<uint64_t>() > INT_MAX
                                   : value.get<int64_t>() > INT_MAX || value.get<int64_t>() < INT_MIN)
      throw InputError(path, "integer " + value.dump() + " is out of range");
    return static_cast<int>(value.get<int64_t>());
  }
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (v != std::floor(v)) throw InputError(path, "expected an integer, got " + describe(value));
    if (v > INT_MAX || v < INT_MIN) throw InputError(path, "integer " + value.dump() + " is out of range");
    return static_cast<int>(v);
  }
  throw InputError(path, "expected an integer, got " + describe(value));
}

bool read_bool(const json& value, const std::string& path) {
  if (!value.is_boolean()) throw InputError(path, "expected true or false, got " + describe(value));
  return value.get<bool>();
}

std::string read_string(const json& value, const std::string& path) {
  if (!value.is_string()) throw InputError(path, "expected a string, got " + describe(value));
  return value.get<std::string>();
}

double read_time(const json& value, const std::string& path) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (auto minutes = parse_clock(text)) return *minutes;
    throw InputError(path, "\"" + text + "\" is not HH:MM (hours 0-47, two-digit minutes)");
  }
  throw InputError(path, "expected a time (minutes or \"HH:MM\"), got " + describe(value));
}

const json& expect_array(const json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "expected an array, got " + describe(value));
  return value;
}

json number_value(double v) {
  constexpr double kExactIntegers = 9007199254740992.0;  // 2^53
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) <= kExactIntegers) return json(static_cast<int64_t>(v));
  return json(v);
}

json time_value(double minutes) {
  if (minutes >= 0 && minutes < 48 * 60 && minutes == std::floor(minutes)) return json(format_clock(minutes));
  return number_value(minutes);
}

}  // namespace nctd::io
