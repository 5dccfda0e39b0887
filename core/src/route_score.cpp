#include "nav/core/route_score.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"

namespace nav {
namespace {

/// Reads a CSV with a header; calls `row` with the values of the named columns.
void readColumns(
    const std::string& path, const std::vector<std::string>& names,
    const std::function<void(std::size_t line, const std::vector<std::int64_t>&)>& row) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the file");
  std::string line;
  std::vector<std::string> cells;
  std::vector<int> index(names.size(), -1);
  std::size_t n = 0;
  bool header = false;
  std::vector<std::int64_t> values(names.size());
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (auto err = splitCsvLine(line, cells)) throw InputError(path, n, *err);
    if (!header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        for (std::size_t k = 0; k < names.size(); ++k) {
          if (cells[i] == names[k]) index[k] = static_cast<int>(i);
        }
      }
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (index[k] < 0) throw InputError(path, n, "the header has no " + names[k] + " column");
      }
      header = true;
      continue;
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto i = static_cast<std::size_t>(index[k]);
      const auto v = i < cells.size() ? parseFiniteDouble(cells[i]) : std::nullopt;
      if (!v || *v != std::floor(*v)) {
        throw InputError(path, n,
                         "column " + names[k] + ": '" + (i < cells.size() ? cells[i] : "") +
                             "' is not an integer id");
      }
      values[k] = static_cast<std::int64_t>(*v);
    }
    row(n, values);
  }
  if (!header) throw InputError(path, 0, "the file is empty");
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
