#pragma once
// Typed, path-aware access to parsed JSON for the readers of SPEC §7. Every
// failure is an InputError naming the JSON path ("users[3].pickup") and the
// rule, so a rejected file tells its author exactly what to fix.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace nctd::io {

// "users" + "pickup" -> "users.pickup"; "" + "name" -> "name".
std::string path_key(const std::string& parent, std::string_view key);
// "users" + 3 -> "users[3]".
std::string path_index(const std::string& parent, size_t index);

// "string \"NaN\"", "number 2.5", "array" ...: what a value is, for messages.
std::string describe(const nlohmann::json& value);

// Checks that root is an object whose "format" is the expected string. Done
// before anything else so that feeding the wrong kind of file says so first.
void check_format(const nlohmann::json& root, std::string_view expected);

// An object whose keys must all be among `known` (unknown keys are an error,
// SPEC §7: a typo must not silently fall back to a default).
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& value, std::string path, std::initializer_list<std::string_view> known)
      : ObjectReader(value, std::move(path), std::vector<std::string_view>(known)) {}
  ObjectReader(const nlohmann::json& value, std::string path, const std::vector<std::string_view>& known);

  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const { return path_key(path_, key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }
  const nlohmann::json* find(std::string_view key) const;  // nullptr when absent
  const nlohmann::json& require(std::string_view key) const;

 private:
  const nlohmann::json& object_;
  std::string path_;
};

double read_number(const nlohmann::json& value, const std::string& path);
// An integer (2.0 is accepted as 2; 2.5 is not) that fits in an int.
int read_int(const nlohmann::json& value, const std::string& path);
bool read_bool(const nlohmann::json& value, const std::string& path);
std::string read_string(const nlohmann::json& value, const std::string& path);
// Minutes since midnight: a number or an "HH:MM" string.
double read_time(const nlohmann::json& value, const std::string& path);
// Throws unless value is an array; returns it.
const nlohmann::json& expect_array(const nlohmann::json& value, const std::string& path);

// Whole numbers are written as JSON integers (readable files), others exactly.
nlohmann::json number_value(double v);
// "HH:MM" for whole minutes in [0, 48h) (what parse_clock reads back), else a number.
nlohmann::json time_value(double minutes);

}  // namespace nctd::io
