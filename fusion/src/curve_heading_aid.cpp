#include "nav/fusion/curve_heading_aid.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/models/road_tangent_model.hpp"

namespace nav::fusion {
namespace {

/// A straight line through two points of an edge: its bearing and where along the edge its
/// middle is. On a bend drawn as a polyline the bearing of the segment under a point is the
/// tangent somewhere else (up to half a vertex's angle off); a chord over a few vertices is the
/// tangent at its middle.
struct Chord {
  double bearing_rad = 0.0;
  double middle_m = 0.0;
  double length_m = 0.0;
};

Chord chordOf(const maps::RoadNetwork& net, EdgeIndex e, double from_m, double to_m) {
  const double len = net.edge(e).length_m;
  const double a = std::clamp(from_m, 0.0, len), b = std::clamp(to_m, 0.0, len);
  Chord c;
  c.middle_m = 0.5 * (a + b);
  c.length_m = b - a;
  if (c.length_m < 1e-3) {
    c.bearing_rad = maps::pointAlongEdge(net, e, c.middle_m).bearing_rad;
    return c;
  }
  const EastNorth p = maps::pointAlongEdge(net, e, a).snapped;
  const EastNorth q = maps::pointAlongEdge(net, e, b).snapped;
  c.bearing_rad = std::atan2(q.east_m - p.east_m, q.north_m - p.north_m);
  return c;
}

}  // namespace

AidDecision<1> CurveHeadingAid::propose(const MapEpoch& epoch, const NavFilter& filter) const {
  const double d = epoch.epoch_distance_m;
  const mapmatch::OnlineMatch& m = epoch.match;
  if (!cfg_.enabled || epoch.reverse || !epoch.epoch_turn_known || d < cfg_.min_distance_m ||
      m.offset_m < d) {
    return AidDecision<1>::none();
  }
  const maps::RoadNetwork& net = *epoch.net;
  const double half = std::max(cfg_.tangent_half_window_m, 0.5 * d);
  const Chord now = chordOf(net, m.edge, m.offset_m - half, m.offset_m + half);
  const Chord back = chordOf(net, m.edge, m.offset_m - d - half, m.offset_m - d + half);
  const double road_turn = wrapPi(now.bearing_rad - back.bearing_rad);
  if (std::abs(road_turn - epoch.epoch_turn_rad) > degToRad(cfg_.follow_max_deg)) {
    return AidDecision<1>::none();
  }
  // The curvature from two chords either side of the car, each over several vertices.
  const double w = cfg_.curvature_window_m;
  const Chord before = chordOf(net, m.edge, now.middle_m - w, now.middle_m);
  const Chord after = chordOf(net, m.edge, now.middle_m, now.middle_m + w);
  const double between_m = after.middle_m - before.middle_m;
  if (between_m < 0.25 * w) return AidDecision<1>::none();  // too near the edge's ends to tell
  models::RoadTangent road;
  road.on_road = maps::pointAlongEdge(net, m.edge, now.middle_m).snapped;
  road.bearing_rad = now.bearing_rad;
  road.curvature_rad_per_m = wrapPi(after.bearing_rad - before.bearing_rad) / between_m;
  Proposal<1> p;
  // The car's path and the drawn road part by a few metres along a bend (corners cut, vertices
  // placed by hand): the bearing at the car's place is uncertain by the curvature times that.
  const double sd_rad =
      std::hypot(degToRad(road_sd_deg_), road.curvature_rad_per_m * cfg_.path_along_sd_m);
  p.measurement = models::roadTangentMeasurement(filter.state(), road, sd_rad);
  // The along-road position is in H so that S counts what it does to the bearing, but a bend
  // does not move it (consider): the drawn bend's geometry and the car's path differ by
  // metres, and on a smooth map error that bias would pile up bend after bend.
  if (!cfg_.moves_position)
    p.movable = StateMask::all().without(StateMask::of({kEast, kNorth, kOdoScale}));
  p.gate_chi2 = cfg_.gate_chi2;
  return AidDecision<1>::fuse(p);
}

}  // namespace nav::fusion
