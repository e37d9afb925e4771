#include "core/clock.h"

#include <cmath>
#include <cstdio>

namespace nctd {

std::optional<double> parse_clock(std::string_view text, bool allow_seconds) {
  double seconds = 0;
  if (allow_seconds && text.size() >= 3 && text[text.size() - 3] == ':' && text.find(':') != text.size() - 3) {
    const std::string_view ss = text.substr(text.size() - 2);
    if (ss[0] < '0' || ss[0] > '5' || ss[1] < '0' || ss[1] > '9') return std::nullopt;
    seconds = (ss[0] - '0') * 10 + (ss[1] - '0');
    text = text.substr(0, text.size() - 3);
  }
  auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0 || colon > 2) return std::nullopt;
  auto hours = text.substr(0, colon);
  auto mins = text.substr(colon + 1);
  if (mins.size() != 2) return std::nullopt;
  auto digits = [](std::string_view s) {
    int v = 0;
    for (char c : s) {
      if (c < '0' || c > '9') return -1;
      v = v * 10 + (c - '0');
    }
    return v;
  };
  int h = digits(hours), m = digits(mins);
  if (h < 0 || m < 0 || h > 47 || m > 59) return std::nullopt;
  return h * 60.0 + m + seconds / 60.0;
}

std::string format_clock(double minutes, bool with_seconds) {
  const char* sign = minutes < 0 ? "-" : "";
  double a = std::fabs(minutes);
  char buf[32];
  if (with_seconds) {
    long total = std::lround(a * 60.0);
    std::snprintf(buf, sizeof buf, "%s%02ld:%02ld:%02ld", sign, total / 3600, (total / 60) % 60, total % 60);
  } else {
    long total = std::lround(a);
    std::snprintf(buf, sizeof buf, "%s%02ld:%02ld", sign, total / 60, total % 60);
  }
  return buf;
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  const long t = std::lround(seconds);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace nctd
