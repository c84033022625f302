#include "core/number_text.h"

#include <charconv>

namespace maglev {

namespace {
// Large enough for any double in any of the three forms: "%.17g" needs 24 characters and
// "%.Nf" at most 309 integer digits plus the decimals (which callers keep small).
constexpr int kBuffer = 400;
constexpr int kMaxPrecision = 60;
}  // namespace

std::string shortest_text(double x) {
  char buf[kBuffer];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string significant_text(double x, int digits) {
  char buf[kBuffer];
  const int p = digits < 1 ? 1 : (digits > kMaxPrecision ? kMaxPrecision : digits);
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, p);
  return std::string(buf, r.ptr);
}

std::string fixed_text(double x, int decimals) {
  char buf[kBuffer];
  const int p = decimals < 0 ? 0 : (decimals > kMaxPrecision ? kMaxPrecision : decimals);
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, p);
  return std::string(buf, r.ptr);
}

}  // namespace maglev
