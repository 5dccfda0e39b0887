#include "nav/maps/memory_road_network.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <stdexcept>

#include "nav/maps/polyline.hpp"

namespace nav::maps {
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace {
using BgPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
/// A road segment: box, first directed edge of its road, segment index.
using IndexValue = std::pair<BgBox, std::uint32_t>;

LatLon extentCentre(const RoadNetworkData& d) {
  double lat0 = 90, lat1 = -90, lon0 = 180, lon1 = -180;
  for (const RoadRecord& r : d.roads) {
    for (const LatLon& p : r.points) {
      lat0 = std::min(lat0, p.lat_deg);
      lat1 = std::max(lat1, p.lat_deg);
      lon0 = std::min(lon0, p.lon_deg);
      lon1 = std::max(lon1, p.lon_deg);
    }
  }
  if (lat0 > lat1) return {0.0, 0.0};
  return {0.5 * (lat0 + lat1), 0.5 * (lon0 + lon1)};
}

std::uint64_t ruleKey(OsmWayId way, NodeIndex via) {
  // Exact while way ids stay below 2^32 (OSM is at 1.4e9).
  return (static_cast<std::uint64_t>(way.value()) << 32) | via.value();
}
}  // namespace

struct MemoryRoadNetwork::SpatialIndex {
  bgi::rtree<IndexValue, bgi::rstar<16>> tree;
};

MemoryRoadNetwork::~MemoryRoadNetwork() = default;

MemoryRoadNetwork::MemoryRoadNetwork(const RoadNetworkData& data)
    : frame_(extentCentre(data)), index_(std::make_unique<SpatialIndex>()) {
  std::unordered_map<std::int64_t, std::uint32_t> node_of;  // graph nodes by OSM id
  edge_point_begin_.push_back(0);
  std::vector<IndexValue> boxes;
  std::vector<EastNorth> pts;
  for (std::size_t ri = 0; ri < data.roads.size(); ++ri) {
    const RoadRecord& r = data.roads[ri];
    if (r.points.size() < 2 || r.node_ids.size() != r.points.size()) {
      throw std::invalid_argument("road " + std::to_string(r.fid) + " of way " +
                                  std::to_string(r.way_id.value()) + " has fewer than 2 points");
    }
    pts.clear();
    for (const LatLon& p : r.points) pts.push_back(frame_.forward(p));
    addRoad(r, static_cast<std::uint32_t>(ri), pts, node_of);
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const BgBox box(BgPoint(std::min(pts[i - 1].east_m, pts[i].east_m),
                              std::min(pts[i - 1].north_m, pts[i].north_m)),
                      BgPoint(std::max(pts[i - 1].east_m, pts[i].east_m),
                              std::max(pts[i - 1].north_m, pts[i].north_m)));
      boxes.emplace_back(box, static_cast<std::uint32_t>(ri));
    }
  }
  buildAdjacency();
  // Turn restrictions at graph nodes (a via node inside a road cannot be turned at).
  for (const TurnRestriction& t : data.restrictions) {
    auto it = node_of.find(t.via_node.value());
    if (it == node_of.end()) continue;
    rules_[ruleKey(t.from_way, NodeIndex(it->second))].push_back({t.to_way, t.only});
    ++restriction_count_;
  }
  index_->tree = bgi::rtree<IndexValue, bgi::rstar<16>>(boxes.begin(), boxes.end());
}

NodeIndex MemoryRoadNetwork::nodeIndex(OsmNodeId id,
                                       std::unordered_map<std::int64_t, std::uint32_t>& node_of) {
  auto [it, fresh] = node_of.emplace(id.value(), static_cast<std::uint32_t>(node_osm_ids_.size()));
  if (fresh) node_osm_ids_.push_back(id);
  return NodeIndex(it->second);
}

void MemoryRoadNetwork::addRoad(const RoadRecord& r, std::uint32_t road,
                                const std::vector<EastNorth>& pts,
                                std::unordered_map<std::int64_t, std::uint32_t>& node_of) {
  const NodeIndex a = nodeIndex(r.node_ids.front(), node_of);
  const NodeIndex b = nodeIndex(r.node_ids.back(), node_of);
  road_first_edge_.push_back(static_cast<std::uint32_t>(edges_.size()));
  const bool fwd = r.oneway != Oneway::kBackward;
  const bool bwd = r.oneway != Oneway::kForward;
  const auto first = static_cast<std::uint32_t>(edges_.size());
  const auto addEdge = [&](bool forward) {
    EdgeInfo e;
    e.from = forward ? a : b;
    e.to = forward ? b : a;
    e.length_m = r.length_m > 0.0 ? r.length_m : polylineLength(pts);
    e.way_id = r.way_id;
    e.road_class = r.road_class;
    e.road = road;
    e.forward = forward;
    e.tunnel = r.tunnel;
    e.lanes = static_cast<std::uint8_t>(r.lanes);
    e.reverse = EdgeIndex(static_cast<std::uint32_t>(edges_.size()));
    edges_.push_back(e);
    if (forward) {
      points_.insert(points_.end(), pts.begin(), pts.end());
      osm_nodes_.insert(osm_nodes_.end(), r.node_ids.begin(), r.node_ids.end());
    } else {
      points_.insert(points_.end(), pts.rbegin(), pts.rend());
      osm_nodes_.insert(osm_nodes_.end(), r.node_ids.rbegin(), r.node_ids.rend());
    }
    edge_point_begin_.push_back(static_cast<std::uint32_t>(points_.size()));
  };
  if (fwd) addEdge(true);
  if (bwd) addEdge(false);
  if (fwd && bwd) {
    edges_[first].reverse = EdgeIndex(first + 1);
    edges_[first + 1].reverse = EdgeIndex(first);
    edges_[first].has_reverse = edges_[first + 1].has_reverse = true;
  }
}

void MemoryRoadNetwork::buildAdjacency() {
  // CSR: the edges out of each node, contiguous.
  out_begin_.assign(node_osm_ids_.size() + 1, 0);
  for (const EdgeInfo& e : edges_) ++out_begin_[e.from.value() + 1];
  for (std::size_t i = 1; i < out_begin_.size(); ++i) out_begin_[i] += out_begin_[i - 1];
  out_edges_.resize(edges_.size());
  std::vector<std::uint32_t> fill(out_begin_.begin(), out_begin_.end() - 1);
  for (std::uint32_t i = 0; i < edges_.size(); ++i) {
    out_edges_[fill[edges_[i].from.value()]++] = EdgeIndex(i);
  }
}

std::span<const EastNorth> MemoryRoadNetwork::geometry(EdgeIndex e) const {
  const std::uint32_t a = edge_point_begin_[e.value()], b = edge_point_begin_[e.value() + 1];
  return {points_.data() + a, b - a};
}

std::span<const OsmNodeId> MemoryRoadNetwork::osmNodes(EdgeIndex e) const {
  const std::uint32_t a = edge_point_begin_[e.value()], b = edge_point_begin_[e.value() + 1];
  return {osm_nodes_.data() + a, b - a};
}

std::span<const EdgeIndex> MemoryRoadNetwork::outEdges(NodeIndex n) const {
  const std::uint32_t a = out_begin_[n.value()], b = out_begin_[n.value() + 1];
  return {out_edges_.data() + a, b - a};
}

bool MemoryRoadNetwork::turnAllowed(EdgeIndex from, EdgeIndex to) const {
  const EdgeInfo& f = edges_[from.value()];
  const EdgeInfo& t = edges_[to.value()];
  if (f.to != t.from) return false;
  if (rules_.empty()) return true;
  auto it = rules_.find(ruleKey(f.way_id, f.to));
  if (it == rules_.end()) return true;
  bool any_only = false, only_match = false;
  for (const Rule& r : it->second) {
    if (r.only) {
      any_only = true;
      only_match = only_match || r.to_way == t.way_id;
    } else if (r.to_way == t.way_id) {
      return false;
    }
  }
  return !any_only || only_match;
}

void MemoryRoadNetwork::nearestEdges(const EastNorth& p, double radius_m,
                                     std::vector<EdgeProjection>& out) const {
  out.clear();
  const BgBox query(BgPoint(p.east_m - radius_m, p.north_m - radius_m),
                    BgPoint(p.east_m + radius_m, p.north_m + radius_m));
  // Roads whose segments touch the box (a road may appear for several segments).
  thread_local std::vector<std::uint32_t> roads;
  if (roads.capacity() < 1024) roads.reserve(1024);  // once per thread: no growth per query
  roads.clear();
  index_->tree.query(bgi::intersects(query),
                     boost::make_function_output_iterator(
                         [&](const IndexValue& v) { roads.push_back(v.second); }));
  std::sort(roads.begin(), roads.end());
  roads.erase(std::unique(roads.begin(), roads.end()), roads.end());
  for (std::uint32_t r : roads) {
    const std::uint32_t first = road_first_edge_[r];
    const std::uint32_t last = r + 1 < road_first_edge_.size()
                                   ? road_first_edge_[r + 1]
                                   : static_cast<std::uint32_t>(edges_.size());
    for (std::uint32_t e = first; e < last; ++e) {
      EdgeProjection pr = projectOntoEdge(*this, EdgeIndex(e), p);
      if (pr.distance_m <= radius_m) out.push_back(pr);
    }
  }
}

std::size_t MemoryRoadNetwork::memoryBytes() const {
  return edges_.capacity() * sizeof(EdgeInfo) + points_.capacity() * sizeof(EastNorth) +
         osm_nodes_.capacity() * sizeof(OsmNodeId) + out_edges_.capacity() * sizeof(EdgeIndex) +
         node_osm_ids_.capacity() * sizeof(OsmNodeId) +
         (edge_point_begin_.capacity() + out_begin_.capacity() + road_first_edge_.capacity()) * 4 +
         index_->tree.size() * (sizeof(IndexValue) + 16);
}

EdgeProjection projectOntoEdge(const RoadNetwork& net, EdgeIndex edge, const EastNorth& p) {
  const PolylineProjection pp = projectOntoPolyline(net.geometry(edge), p);
  EdgeProjection r;
  r.edge = edge;
  r.distance_m = pp.distance_m;
  // Plane length and geodesic length differ by parts per million; offsets use the geodesic one.
  r.offset_m = std::min(pp.offset_m, net.edge(edge).length_m);
  r.cross_track_m = pp.cross_track_m;
  r.snapped = pp.point;
  r.bearing_rad = pp.bearing_rad;
  return r;
}

double trueBearingRad(const RoadNetwork& net, const EdgeProjection& p) {
  return p.bearing_rad + net.frame().distortionAt(p.snapped).convergence_rad;
}

double networkRadiusM(const RoadNetwork& net) {
  double r = 0.0;
  for (std::uint32_t e = 0; e < net.edgeCount(); ++e) {
    for (const EastNorth& p : net.geometry(EdgeIndex(e)))
      r = std::max(r, std::hypot(p.east_m, p.north_m));
  }
  return r;
}

EdgeProjection pointAlongEdge(const RoadNetwork& net, EdgeIndex edge, double offset_m) {
  const PolylineProjection pp = pointAtOffset(net.geometry(edge), offset_m);
  EdgeProjection r;
  r.edge = edge;
  r.offset_m = pp.offset_m;
  r.snapped = pp.point;
  r.bearing_rad = pp.bearing_rad;
  return r;
}

}  // namespace nav::maps
