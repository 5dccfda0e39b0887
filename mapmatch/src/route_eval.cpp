#include "nav/mapmatch/route_eval.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <map>

namespace nav::mapmatch {

std::vector<Segment> routeSegments(const std::vector<RouteNode>& nodes) {
  std::vector<Segment> out;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i].piece == nodes[i - 1].piece && nodes[i].node != nodes[i - 1].node) {
      out.emplace_back(nodes[i - 1].node.value(), nodes[i].node.value());
    }
  }
  return out;
}

RouteScore scoreRouteOnMap(const maps::RoadNetworkData& map, const std::vector<Segment>& truth,
                           const std::vector<Segment>& matched) {
  std::map<Segment, double> lengths;
  const auto& geod = GeographicLib::Geodesic::WGS84();
  for (const auto& r : map.roads) {
    for (std::size_t i = 1; i < r.points.size(); ++i) {
      double s12 = 0.0;
      geod.Inverse(r.points[i - 1].lat_deg, r.points[i - 1].lon_deg, r.points[i].lat_deg,
                   r.points[i].lon_deg, s12);
      lengths[{r.node_ids[i - 1].value(), r.node_ids[i].value()}] = s12;
      lengths[{r.node_ids[i].value(), r.node_ids[i - 1].value()}] = s12;
    }
  }
  return scoreRoute(truth, matched, [&](const Segment& seg) {
    const auto it = lengths.find(seg);
    return it == lengths.end() ? std::nan("") : it->second;
  });
}

}  // namespace nav::mapmatch
