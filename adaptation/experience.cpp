#include "adaptation/experience.h"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>

namespace ebba::adaptation {

const char* selectionName(Selection s) {
  return s == Selection::Auto ? "auto" : "manual";
}

bool parseSelection(const std::string& s, Selection* out) {
  if (s == "manual") {
    *out = Selection::Manual;
  } else if (s == "auto") {
    *out = Selection::Auto;
  } else {
    return false;
  }
  return true;
}

std::string isoUtcNow() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buf;
}

bool isIsoUtc(const std::string& s) {
  // YYYY-MM-DDTHH:MM:SS then optional .digits, then Z
  const char* pattern = "dddd-dd-ddTdd:dd:dd";
  size_t i = 0;
  for (; pattern[i]; ++i) {
    if (i >= s.size()) return false;
    const bool digit = std::isdigit(static_cast<unsigned char>(s[i])) != 0;
    if (pattern[i] == 'd' ? !digit : s[i] != pattern[i]) return false;
  }
  if (i < s.size() && s[i] == '.') {
    ++i;
    const size_t start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    if (i == start) return false;
  }
  if (i + 1 != s.size() || s[i] != 'Z') return false;
  const int month = std::stoi(s.substr(5, 2)), day = std::stoi(s.substr(8, 2));
  const int hour = std::stoi(s.substr(11, 2)), minute = std::stoi(s.substr(14, 2));
  const int second = std::stoi(s.substr(17, 2));
  return month >= 1 && month <= 12 && day >= 1 && day <= 31 && hour < 24 && minute < 60 &&
         second <= 60;
}

}  // namespace ebba::adaptation
