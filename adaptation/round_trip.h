// Shortest round-trip text of a double (std::to_chars): what the library files and CSV exports
// write, so that reading the text back gives the same bits and export -> import -> export is
// byte-identical.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace ebba::adaptation {

inline std::string roundTrip(double v) {
  if (std::isnan(v)) return "nan";
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// Parses the whole of `s` as a number ("nan" allowed when allow_nan); false on anything else.
inline bool parseRoundTrip(const std::string& s, double* out, bool allow_nan) {
  if (s == "nan" || s == "NaN") {
    if (!allow_nan) return false;
    *out = std::nan("");
    return true;
  }
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

}  // namespace ebba::adaptation
