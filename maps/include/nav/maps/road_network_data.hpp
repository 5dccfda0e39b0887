#pragma once
/// @file road_network_data.hpp
/// Roads as imported or loaded, before the in-memory graph is built: what the GeoPackage's
/// `roads` layer holds, and what tests draw by hand.

#include <cstdint>
#include <string>
#include <vector>

#include "nav/core/ids.hpp"
#include "nav/core/local_frame.hpp"
#include "nav/maps/road_class.hpp"

namespace nav::maps {

/// Direction a road may be driven in.
enum class Oneway : std::int8_t { kBackward = -1, kBoth = 0, kForward = 1 };

/// One piece of an OSM way between intersections (one `roads` feature, one graph edge pair).
struct RoadRecord {
  std::int64_t fid = 0;  ///< feature id in the GeoPackage (0 when not from one)
  OsmWayId way_id;
  std::vector<OsmNodeId> node_ids;  ///< every OSM node along the piece, in way order
  std::vector<LatLon> points;       ///< their positions
  double length_m = 0.0;            ///< geodesic length
  Oneway oneway = Oneway::kBoth;
  RoadClass road_class = RoadClass::kUnclassified;
  std::string name;
  double maxspeed_kph = 0.0;  ///< 0 when not tagged
  int lanes = 0;              ///< OSM `lanes`: both directions of a two-way road; 0 when not tagged
  bool tunnel = false;        ///< tunnel=yes (or building_passage, covered): no GPS inside
};

/// A `type=restriction` relation: from a way, via a node, to a way.
struct TurnRestriction {
  OsmWayId from_way;
  OsmNodeId via_node;
  OsmWayId to_way;
  bool only = false;  ///< only_* (else no_*)
};

struct RoadNetworkData {
  std::vector<RoadRecord> roads;
  std::vector<TurnRestriction> restrictions;
};

}  // namespace nav::maps
