#pragma once
/// @file memory_road_network.hpp
/// The road network held in memory: compact arrays, a Boost.Geometry R-tree over road
/// segments, CSR adjacency. Immutable after construction; const queries are thread-safe.
/// Positions are in the plane of one LocalFrame at the map's centre (conformal: its convergence
/// and scale at any point turn and stretch plane bearings and lengths into true ones).

#include <memory>
#include <unordered_map>

#include "nav/maps/road_network.hpp"
#include "nav/maps/road_network_data.hpp"

namespace nav::maps {

class MemoryRoadNetwork final : public RoadNetwork {
 public:
  /// Builds the graph. Throws std::invalid_argument for a road with fewer than two points.
  explicit MemoryRoadNetwork(const RoadNetworkData& data);
  ~MemoryRoadNetwork() override;

  const LocalFrame& frame() const override { return frame_; }
  std::size_t edgeCount() const override { return edges_.size(); }
  std::size_t nodeCount() const override { return node_osm_ids_.size(); }
  const EdgeInfo& edge(EdgeIndex e) const override { return edges_[e.value()]; }
  std::span<const EastNorth> geometry(EdgeIndex e) const override;
  std::span<const OsmNodeId> osmNodes(EdgeIndex e) const override;
  std::span<const EdgeIndex> outEdges(NodeIndex n) const override;
  bool turnAllowed(EdgeIndex from, EdgeIndex to) const override;
  void nearestEdges(const EastNorth& p, double radius_m,
                    std::vector<EdgeProjection>& out) const override;

  /// OSM id of a graph node.
  OsmNodeId osmId(NodeIndex n) const { return node_osm_ids_[n.value()]; }
  std::size_t roadCount() const { return road_first_edge_.size(); }
  std::size_t restrictionCount() const { return restriction_count_; }
  /// Bytes held by the arrays and the index (approximate).
  std::size_t memoryBytes() const;

 private:
  struct SpatialIndex;
  /// The graph node of an OSM node, new ones numbered in order.
  NodeIndex nodeIndex(OsmNodeId id, std::unordered_map<std::int64_t, std::uint32_t>& node_of);
  /// One road's directed edges (both ways unless one-way) with their geometry.
  void addRoad(const RoadRecord& r, std::uint32_t road, const std::vector<EastNorth>& pts,
               std::unordered_map<std::int64_t, std::uint32_t>& node_of);
  void buildAdjacency();
  LocalFrame frame_;
  std::vector<EdgeInfo> edges_;
  std::vector<std::uint32_t> edge_point_begin_;  ///< size edges + 1, into points_/osm_nodes_
  std::vector<EastNorth> points_;
  std::vector<OsmNodeId> osm_nodes_;
  std::vector<std::uint32_t> out_begin_;  ///< CSR, size nodes + 1
  std::vector<EdgeIndex> out_edges_;
  std::vector<OsmNodeId> node_osm_ids_;
  std::vector<std::uint32_t> road_first_edge_;  ///< first directed edge of each road
  /// (from way, via node index) -> restrictions there.
  struct Rule {
    OsmWayId to_way;
    bool only;
  };
  std::unordered_map<std::uint64_t, std::vector<Rule>> rules_;
  std::size_t restriction_count_ = 0;
  std::unique_ptr<SpatialIndex> index_;
};

}  // namespace nav::maps
