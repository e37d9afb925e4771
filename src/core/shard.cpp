#include "core/shard.h"

#include <algorithm>
#include <optional>

#include "core/errors.h"

namespace nctd {

Shard parse_shard(std::string_view text, const std::string& field) {
  auto number = [](std::string_view s) -> std::optional<int> {
    if (s.empty() || s.size() > 6 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return std::nullopt;
    return std::stoi(std::string(s));
  };
  const size_t slash = text.find('/');
  const auto k = slash == std::string_view::npos ? std::nullopt : number(text.substr(0, slash));
  const auto n = slash == std::string_view::npos ? std::nullopt : number(text.substr(slash + 1));
  if (!k || !n)
    throw InputError(field,
                     "expected k/n with whole numbers 1 <= k <= n (e.g. 2/4), got \"" + std::string(text) + "\"");
  if (*n < 1 || *k < 1 || *k > *n)
    throw InputError(field, "needs 1 <= k <= n, got " + std::to_string(*k) + "/" + std::to_string(*n));
  return {*k, *n};
}

}  // namespace nctd
