#pragma once
/// @file csv_line.hpp
/// Splitting one CSV record (RFC 4180 quoting) into cells, and strict number parsing.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nav {

/// Splits `line` (no trailing newline) at commas into `cells`, honouring double quotes.
/// Reuses the storage of `cells`. Returns an error text on broken quoting, else nullopt.
std::optional<std::string> splitCsvLine(std::string_view line, std::vector<std::string>& cells);

/// Parses a finite decimal number, allowing surrounding spaces. Rejects empty text, trailing
/// garbage, `nan` and `inf`.
std::optional<double> parseFiniteDouble(std::string_view text);

/// Parses a whole decimal integer that fits in 64 bits (an OSM id), allowing surrounding
/// spaces: read as an integer, never through a double (ids above 2^53 stay exact).
std::optional<std::int64_t> parseInt64(std::string_view text);

/// `s` without leading and trailing spaces, tabs and carriage returns.
std::string trimSpaces(const std::string& s);

}  // namespace nav
