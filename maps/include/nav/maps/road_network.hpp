#pragma once
/// @file road_network.hpp
/// The road network as the matcher and the engine see it: directed edges in the map's local
/// east/north frame, candidate search, turn rules. Implemented in memory (MemoryRoadNetwork),
/// loaded from a GeoPackage or drawn by hand in tests. No SQLite or OSM type appears here.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "nav/core/ids.hpp"
#include "nav/core/local_frame.hpp"
#include "nav/maps/road_class.hpp"

namespace nav::maps {

/// A directed edge: one road driven in one direction.
struct EdgeInfo {
  NodeIndex from;
  NodeIndex to;
  double length_m = 0.0;
  OsmWayId way_id;
  RoadClass road_class = RoadClass::kUnclassified;
  std::uint32_t road = 0;  ///< index of the road (GeoPackage feature) it drives
  bool forward = true;     ///< along the OSM way's node order
  EdgeIndex reverse;       ///< the same road the other way, if drivable (else itself)
  bool has_reverse = false;
  bool tunnel = false;  ///< no sky: a GPS fix is evidence against it
  /// Lanes across the road (OSM `lanes`: both directions of a two-way road), 0 when not tagged.
  std::uint8_t lanes = 0;
};

/// Where a point falls on an edge.
struct EdgeProjection {
  EdgeIndex edge;
  double distance_m = 0.0;     ///< from the point to the snapped point
  double offset_m = 0.0;       ///< along the edge, from its start, in the direction of travel
  double cross_track_m = 0.0;  ///< signed: positive when the point is right of the edge
  EastNorth snapped;
  double bearing_rad = 0.0;  ///< of the edge at the snapped point, clockwise from north
};

class RoadNetwork {
 public:
  virtual ~RoadNetwork() = default;

  /// The frame all positions of this network are in.
  virtual const LocalFrame& frame() const = 0;
  virtual std::size_t edgeCount() const = 0;
  virtual std::size_t nodeCount() const = 0;
  virtual const EdgeInfo& edge(EdgeIndex e) const = 0;
  /// The edge's polyline in its direction of travel (at least two points).
  virtual std::span<const EastNorth> geometry(EdgeIndex e) const = 0;
  /// OSM node ids along the edge in its direction of travel.
  virtual std::span<const OsmNodeId> osmNodes(EdgeIndex e) const = 0;
  /// Edges leaving a node.
  virtual std::span<const EdgeIndex> outEdges(NodeIndex n) const = 0;
  /// May a car go from edge `from` onto edge `to` (which starts where `from` ends)? Honours
  /// turn restrictions; U-turns are the router's business.
  virtual bool turnAllowed(EdgeIndex from, EdgeIndex to) const = 0;
  /// Every edge passing within `radius_m` of `p`, with its projection, appended to `out`
  /// (cleared first). Both directions of a two-way road are returned.
  virtual void nearestEdges(const EastNorth& p, double radius_m,
                            std::vector<EdgeProjection>& out) const = 0;
};

/// How far the network's roads reach from its frame's origin, metres (one pass over them).
double networkRadiusM(const RoadNetwork& net);

/// Projects `p` onto `edge`'s polyline.
EdgeProjection projectOntoEdge(const RoadNetwork& net, EdgeIndex edge, const EastNorth& p);
/// The point and bearing at `offset_m` along the edge (clamped to its length).
EdgeProjection pointAlongEdge(const RoadNetwork& net, EdgeIndex edge, double offset_m);
/// The edge's bearing at a projection as a true one (clockwise from true north, radians): the
/// grid bearing (EdgeProjection::bearing_rad) turned by the frame's convergence there.
double trueBearingRad(const RoadNetwork& net, const EdgeProjection& p);

}  // namespace nav::maps
