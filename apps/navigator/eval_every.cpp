#include "eval_every.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <unordered_map>

#include "args.hpp"
#include "commands.hpp"
#include "match_config.hpp"
#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/route_score.hpp"
#include "nav/mapmatch/route_eval.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "trace_observations.hpp"

namespace nav::cli {
namespace {

std::vector<std::size_t> parseIntervals(const std::string& text) {
  std::vector<std::string> parts;
  splitCsvLine(text, parts);
  std::vector<std::size_t> out;
  for (const std::string& p : parts) {
    const auto v = parseInt64(p);
    if (!v || *v < 1 || *v > 3600) {
      throw UsageError("option --every: '" + text +
                       "' is not a list of intervals 1..3600 (1,10,30)");
    }
    out.push_back(static_cast<std::size_t>(*v));
  }
  if (out.empty()) throw UsageError("option --every needs at least one interval");
  return out;
}

/// Distance from `p` to the segment a-b, metres (the map's plane).
double distanceToSegment(const EastNorth& p, const EastNorth& a, const EastNorth& b) {
  const double dx = b.east_m - a.east_m, dy = b.north_m - a.north_m;
  const double len2 = dx * dx + dy * dy;
  const double u =
      len2 > 0
          ? std::clamp(((p.east_m - a.east_m) * dx + (p.north_m - a.north_m) * dy) / len2, 0.0, 1.0)
          : 0.0;
  return std::hypot(p.east_m - (a.east_m + u * dx), p.north_m - (a.north_m + u * dy));
}

/// The truth's segments in the map's plane (NaN where a node is not on the map).
struct TruthGeometry {
  std::vector<std::pair<EastNorth, EastNorth>> segments;
};

TruthGeometry truthGeometry(const maps::RoadNetworkData& data, const maps::RoadNetwork& net,
                            const std::vector<Segment>& truth) {
  std::unordered_map<std::int64_t, LatLon> node;
  for (const auto& r : data.roads) {
    for (std::size_t i = 0; i < r.node_ids.size() && i < r.points.size(); ++i) {
      node[r.node_ids[i].value()] = r.points[i];
    }
  }
  TruthGeometry g;
  const EastNorth none{kNaN, kNaN};
  for (const Segment& s : truth) {
    const auto a = node.find(s.first), b = node.find(s.second);
    g.segments.emplace_back(a == node.end() ? none : net.frame().forward(a->second),
                            b == node.end() ? none : net.frame().forward(b->second));
  }
  return g;
}

/// The documented trim rule: the truth from the segment nearest the first kept fix to the
/// segment nearest the last kept fix (searched from the first one on; ties to the earlier).
std::vector<Segment> trimmedTruth(const std::vector<Segment>& truth, const TruthGeometry& g,
                                  const EastNorth& first, const EastNorth& last) {
  const auto nearest = [&](const EastNorth& p, std::size_t from) {
    std::size_t best = from;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = from; i < g.segments.size(); ++i) {
      const double d = distanceToSegment(p, g.segments[i].first, g.segments[i].second);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    return best;
  };
  if (truth.empty()) return truth;
  const std::size_t a = nearest(first, 0), b = nearest(last, a);
  return {truth.begin() + static_cast<std::ptrdiff_t>(a),
          truth.begin() + static_cast<std::ptrdiff_t>(b) + 1};
}

std::vector<Segment> matchedSegments(const maps::RoadNetwork& net,
                                     const mapmatch::MatchResult& res) {
  const auto nodes = mapmatch::routeNodes(net, res.pieces);
  std::vector<Segment> out;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i].piece == nodes[i - 1].piece) {
      out.emplace_back(nodes[i - 1].node.value(), nodes[i].node.value());
    }
  }
  return out;
}

}  // namespace

nlohmann::json evalEvery(const Args& args, bool json) {
  const std::vector<std::size_t> intervals = parseIntervals(args.required("every"));
  const maps::RoadNetworkData data = maps::readGeoPackage(args.required("map"));
  const maps::MemoryRoadNetwork net(data);
  const gps::GpsTrace trace = gps::readGpsTrace(args.required("gps"));
  const std::vector<Segment> truth = readTruthRouteCsv(args.required("gt-route"));
  if (trace.fixes.empty()) throw InputError(args.required("gps"), 0, "the trace has no fix");
  const TruthGeometry geometry = truthGeometry(data, net, truth);
  const auto config = args.value("config");
  const mapmatch::MatchConfig cfg = config ? readMatchConfig(*config) : mapmatch::MatchConfig{};
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf(
        "every  runs  accuracy mean  worst   mismatch mean  worst   (truth trimmed to the "
        "kept fixes)\n");
  }
  for (const std::size_t every : intervals) {
    double acc_sum = 0, acc_worst = 1, mis_sum = 0, mis_worst = 0;
    std::size_t runs = 0;
    for (std::size_t offset = 0; offset < every && offset < trace.fixes.size(); ++offset) {
      if (interrupted()) return nullptr;
      std::vector<std::size_t> index;
      const auto obs = traceObservations(trace, net, {every, offset, true, {}}, index);
      if (obs.size() < 2) continue;
      const mapmatch::MatchResult res = mapmatch::matchTrace(net, obs, cfg);
      const auto cut = trimmedTruth(truth, geometry, obs.front().position, obs.back().position);
      const RouteScore s = mapmatch::scoreRouteOnMap(data, cut, matchedSegments(net, res));
      acc_sum += s.accuracy();
      mis_sum += s.mismatch();
      acc_worst = std::min(acc_worst, s.accuracy());
      mis_worst = std::max(mis_worst, s.mismatch());
      ++runs;
    }
    const double n = std::max<double>(static_cast<double>(runs), 1.0);
    rows.push_back({{"every", every},
                    {"runs", runs},
                    {"accuracy_mean", acc_sum / n},
                    {"accuracy_worst", acc_worst},
                    {"mismatch_mean", mis_sum / n},
                    {"mismatch_worst", mis_worst}});
    if (!json) {
      std::printf("%5zu  %4zu  %13.4f  %6.4f  %13.4f  %6.4f\n", every, runs, acc_sum / n, acc_worst,
                  mis_sum / n, mis_worst);
    }
  }
  return {{"every", rows}};
}

}  // namespace nav::cli
