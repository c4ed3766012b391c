#include "core/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace ebba {
namespace {
std::string_view dropPlus(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  return t;
}
}  // namespace

std::optional<double> parseDouble(std::string_view text) {
  const std::string_view t = dropPlus(text);
  if (t.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view text) {
  const std::string_view t = dropPlus(text);
  if (t.empty()) return std::nullopt;
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<unsigned long long> parseUnsigned(std::string_view text) {
  const std::string_view t = dropPlus(text);
  if (t.empty() || t[0] == '-') return std::nullopt;
  unsigned long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::string formatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string formatDouble(double v, int precision) {
  char buf[128];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  return std::string(buf, r.ptr);
}

std::string formatClock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "-";
  const long long t = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, t / 60 % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", t / 60, t % 60);
  }
  return buf;
}

}  // namespace ebba
