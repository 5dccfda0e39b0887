#include "nav/mapmatch/route_output.hpp"

#include <cmath>

namespace nav::mapmatch {
namespace {

/// Index of the segment (between node k and k+1) holding `offset_m` along the edge.
std::size_t segmentAt(const maps::RoadNetwork& net, EdgeIndex e, double offset_m) {
  const auto g = net.geometry(e);
  double plane = 0.0;
  for (std::size_t i = 1; i < g.size(); ++i) {
    plane += std::hypot(g[i].east_m - g[i - 1].east_m, g[i].north_m - g[i - 1].north_m);
  }
  const double scale = plane > 0.0 ? net.edge(e).length_m / plane : 1.0;
  double walked = 0.0;
  for (std::size_t i = 1; i < g.size(); ++i) {
    walked += scale * std::hypot(g[i].east_m - g[i - 1].east_m, g[i].north_m - g[i - 1].north_m);
    if (offset_m < walked || i + 1 == g.size()) return i - 1;
  }
  return 0;
}

}  // namespace

std::vector<RouteNode> routeNodes(const maps::RoadNetwork& net,
                                  const std::vector<RoutePiece>& pieces) {
  std::vector<RouteNode> out;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const RoutePiece& rp = pieces[p];
    if (rp.edges.empty()) continue;
    const int piece = static_cast<int>(p);
    for (std::size_t k = 0; k < rp.edges.size(); ++k) {
      const EdgeIndex e = rp.edges[k];
      const auto nodes = net.osmNodes(e);
      std::size_t first = 0, last = nodes.size() - 1;
      if (k == 0) first = segmentAt(net, e, rp.start_offset_m);
      if (k + 1 == rp.edges.size()) last = segmentAt(net, e, rp.end_offset_m) + 1;
      if (k > 0) first = std::max<std::size_t>(first, 1);  // shared with the previous edge
      if (k == 0 && rp.edges.size() == 1 && last <= first) last = first + 1;
      for (std::size_t i = first; i <= last && i < nodes.size(); ++i)
        out.push_back({nodes[i], piece});
    }
  }
  return out;
}

void writeRouteCsv(std::ostream& out, const std::vector<RouteNode>& nodes) {
  out << "osm_node_id,piece\n";
  for (const RouteNode& n : nodes) out << n.node.value() << ',' << n.piece << '\n';
}

}  // namespace nav::mapmatch
