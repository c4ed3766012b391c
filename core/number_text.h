// Locale-independent number text: parsing and printing that read and write '.' as the decimal
// point whatever LC_NUMERIC says (Qt sets the C locale from LANG, so strtod/printf would read
// "0.0" as 0 and write "0,5" under de_DE). Every file format of EBBA goes through these.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ebba {

// The whole text must be a number (an optional leading '+' is accepted, no spaces); returns
// nullopt otherwise. Values out of double's range are nullopt too; inf and nan are accepted
// (callers that need a finite value check std::isfinite).
std::optional<double> parseDouble(std::string_view text);
// Base-10 integer, the whole text; nullopt on anything else or on overflow.
std::optional<long long> parseInteger(std::string_view text);
std::optional<unsigned long long> parseUnsigned(std::string_view text);

// Shortest text that reads back to exactly `v` (round trip), e.g. "0.1", "1e+308".
std::string formatDouble(double v);
// printf("%.{precision}g") without the locale.
std::string formatDouble(double v, int precision);
// A duration for progress lines: "m:ss", or "h:mm:ss" from an hour on, rounded to the second;
// "-" for a negative or non-finite one (a time left not yet known).
std::string formatClock(double seconds);

}  // namespace ebba
