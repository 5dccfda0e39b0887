#include "nav/core/csv_line.hpp"

#include <charconv>
#include <cmath>

namespace nav {

std::optional<std::string> splitCsvLine(std::string_view line, std::vector<std::string>& cells) {
  std::size_t n = 0;
  auto next_cell = [&]() -> std::string& {
    if (n == cells.size()) cells.emplace_back();
    std::string& c = cells[n++];
    c.clear();
    return c;
  };
  std::string* cell = &next_cell();
  std::size_t i = 0;
  bool at_cell_start = true;
  while (i < line.size()) {
    const char ch = line[i];
    if (at_cell_start && ch == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell->push_back('"');
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        cell->push_back(line[i++]);
      }
      if (!closed) return "broken quoting: a quoted cell is not closed";
      if (i < line.size() && line[i] != ',') return "broken quoting: text after a closing quote";
      at_cell_start = false;
      continue;
    }
    if (ch == ',') {
      cell = &next_cell();
      at_cell_start = true;
      ++i;
      continue;
    }
    if (ch == '"') return "broken quoting: a quote inside an unquoted cell";
    cell->push_back(ch);
    at_cell_start = false;
    ++i;
  }
  cells.resize(n);
  return std::nullopt;
}

std::optional<double> parseFiniteDouble(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> parseInt64(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string trimSpaces(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace nav
