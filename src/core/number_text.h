#pragma once
/// @file Numbers as text, in the "C" locale, for messages, reports and files. The one home of
/// number formatting: a module that prints a number picks one of these three forms.
#include <string>

namespace maglev {

/// The shortest text that reads back as exactly `x` (std::to_chars, no precision): for files
/// that must round-trip, such as systems, configurations and CSV signals.
std::string shortest_text(double x);

/// `x` with `digits` significant digits, as printf's "%.<digits>g" (and an ostream's default
/// float format with precision `digits`): for messages and labels.
std::string significant_text(double x, int digits);

/// `x` with `decimals` digits after the point, as printf's "%.<decimals>f": for report tables.
std::string fixed_text(double x, int decimals);

}  // namespace maglev
