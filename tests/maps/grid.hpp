#pragma once
// Tiny road grids drawn by hand in metres, for the map and matcher tests.
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "nav/maps/memory_road_network.hpp"

namespace nav::test {

/// A grid drawer: nodes at metre coordinates, roads between them (optionally through bends).
class GridDrawer {
 public:
  GridDrawer() : frame_({45.0, 7.0}) {}
  /// A node with OSM id `id` at (east, north) metres from the drawing's origin.
  void node(std::int64_t id, double east_m, double north_m) {
    nodes_.emplace_back(id, frame_.reverse({east_m, north_m}));
  }
  /// A road through the listed node ids; its way id is `way`.
  void road(std::int64_t way, std::initializer_list<std::int64_t> ids,
            maps::Oneway oneway = maps::Oneway::kBoth,
            maps::RoadClass cls = maps::RoadClass::kResidential) {
    roadFromList(way, std::vector<std::int64_t>(ids), oneway, cls);
  }
  /// The same for a list of node ids built at run time (a closed way repeats its first id).
  void roadFromList(std::int64_t way, const std::vector<std::int64_t>& ids,
                    maps::Oneway oneway = maps::Oneway::kBoth,
                    maps::RoadClass cls = maps::RoadClass::kResidential) {
    maps::RoadRecord r;
    r.way_id = OsmWayId(way);
    for (std::int64_t id : ids) {
      r.node_ids.emplace_back(id);
      r.points.push_back(find(id));
    }
    r.oneway = oneway;
    r.road_class = cls;
    data_.roads.push_back(r);
  }
  void restriction(std::int64_t from_way, std::int64_t via, std::int64_t to_way, bool only) {
    data_.restrictions.push_back({OsmWayId(from_way), OsmNodeId(via), OsmWayId(to_way), only});
  }
  maps::MemoryRoadNetwork build() const { return maps::MemoryRoadNetwork(data_); }
  const maps::RoadNetworkData& data() const { return data_; }

 private:
  LatLon find(std::int64_t id) const {
    for (const auto& [n, p] : nodes_) {
      if (n == id) return p;
    }
    throw std::invalid_argument("grid: no node " + std::to_string(id));
  }
  LocalFrame frame_;
  std::vector<std::pair<std::int64_t, LatLon>> nodes_;
  maps::RoadNetworkData data_;
};

/// The edge of `net` that drives way `way` from OSM node `from` (nullopt if none).
inline std::optional<EdgeIndex> edgeOf(const maps::RoadNetwork& net, std::int64_t way,
                                       std::int64_t from) {
  for (std::uint32_t e = 0; e < net.edgeCount(); ++e) {
    const auto& info = net.edge(EdgeIndex(e));
    if (info.way_id.value() == way && net.osmNodes(EdgeIndex(e)).front().value() == from) {
      return EdgeIndex(e);
    }
  }
  return std::nullopt;
}

/// The edge of `net` that drives way `way` in its drawn direction (the first edge if none).
inline EdgeIndex forwardEdgeOf(const maps::RoadNetwork& net, std::int64_t way) {
  for (std::uint32_t e = 0; e < net.edgeCount(); ++e) {
    const auto& info = net.edge(EdgeIndex(e));
    if (info.way_id.value() == way && info.forward) return EdgeIndex(e);
  }
  return EdgeIndex(0);
}

}  // namespace nav::test
