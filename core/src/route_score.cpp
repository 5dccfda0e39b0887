#include "nav/core/route_score.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"

namespace nav {
namespace {

/// The index of each of `names` in a header row; an error names the missing column.
std::vector<std::size_t> columnIndex(const std::vector<std::string>& header,
                                     const std::vector<std::string>& names, const std::string& path,
                                     std::size_t line) {
  std::vector<std::size_t> index;
  for (const std::string& name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path, line, "the header has no " + name + " column");
    index.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  return index;
}

/// The named cells of a row as integer ids; an error names the column and the cell.
void idsOf(const std::vector<std::string>& cells, const std::vector<std::size_t>& index,
           const std::vector<std::string>& names, const std::string& path, std::size_t line,
           std::vector<std::int64_t>& values) {
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::size_t i = index[k];
    const std::string cell = i < cells.size() ? cells[i] : "";
    const auto v = parseInt64(cell);
    if (!v) {
      throw InputError(path, line,
                       "column " + names[k] + ": '" + cell + "' is not an integer id (64 bits)");
    }
    values[k] = *v;
  }
}

/// Reads a CSV with a header; calls `row` with the values of the named columns.
void readColumns(
    const std::string& path, const std::vector<std::string>& names,
    const std::function<void(std::size_t line, const std::vector<std::int64_t>&)>& row) {
  LineInput in(path);
  std::string line;
  std::vector<std::string> cells;
  std::optional<std::vector<std::size_t>> index;  // from the header
  std::size_t n = 0;
  std::vector<std::int64_t> values(names.size());
  while (in.getline(line)) {
    n = in.lineNumber();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (auto err = splitCsvLine(line, cells)) throw InputError(path, n, *err);
    if (!index) {
      index = columnIndex(cells, names, path, n);
      continue;
    }
    idsOf(cells, *index, names, path, n, values);
    row(n, values);
  }
  if (!index) throw InputError(path, 0, "the file is empty");
}

}  // namespace

RouteScore scoreRoute(const std::vector<Segment>& truth, const std::vector<Segment>& matched,
                      const std::function<double(const Segment&)>& length_m) {
  const std::set<Segment> t(truth.begin(), truth.end());
  const std::set<Segment> m(matched.begin(), matched.end());
  RouteScore s;
  s.truth_segments = t.size();
  s.matched_segments = m.size();
  auto len = [&](const Segment& seg) {
    const double l = length_m(seg);
    if (!std::isfinite(l)) {
      ++s.unknown_segments;
      return 0.0;
    }
    return l;
  };
  for (const Segment& seg : t) {
    const double l = len(seg);
    s.truth_m += l;
    if (m.count(seg))
      s.common_m += l;
    else
      s.missing_m += l;
  }
  for (const Segment& seg : m) {
    const double l = len(seg);
    s.matched_m += l;
    if (!t.count(seg)) s.extra_m += l;
  }
  return s;
}

std::vector<Segment> readRouteCsv(const std::string& path) {
  std::vector<Segment> out;
  std::int64_t prev_node = 0, prev_piece = -1;
  readColumns(path, {"osm_node_id", "piece"}, [&](std::size_t, const std::vector<std::int64_t>& v) {
    if (v[1] == prev_piece && v[0] != prev_node) out.emplace_back(prev_node, v[0]);
    prev_node = v[0];
    prev_piece = v[1];
  });
  return out;
}

std::vector<Segment> readTruthRouteCsv(const std::string& path) {
  std::vector<Segment> out;
  readColumns(
      path, {"from_node_id", "to_node_id"},
      [&](std::size_t, const std::vector<std::int64_t>& v) { out.emplace_back(v[0], v[1]); });
  return out;
}

}  // namespace nav
