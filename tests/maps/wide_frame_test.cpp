// A map as wide as a country: the plane its roads are kept in turns and stretches them away from
// its middle; what reaches the engine (bearings, distances) must not.
#include <gtest/gtest.h>
#include <GeographicLib/Geodesic.hpp>

#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/maps/memory_road_network.hpp"

namespace nav::maps {
namespace {

/// A 200-m road from `start` at true bearing `azimuth_deg` (geodesic), way `id`.
RoadRecord road(std::int64_t id, const LatLon& start, double azimuth_deg) {
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(start.lat_deg, start.lon_deg, azimuth_deg, 200.0, lat,
                                          lon);
  RoadRecord r;
  r.way_id = OsmWayId(id);
  r.node_ids = {OsmNodeId(10 * id), OsmNodeId(10 * id + 1)};
  r.points = {start, {lat, lon}};
  r.length_m = 200.0;
  return r;
}

TEST(WideFrame, GivenARoad500kmFromTheMapsCentreWhenItsBearingIsReadThenItIsTheGeodesicOne) {
  // GIVEN a map from 8.0 E to 21.7 E at 49 N (its centre near 14.85 E, ~500 km from each end)
  // with a road at its west end heading 30 deg true
  RoadNetworkData data;
  const LatLon west{49.0, 8.0};
  data.roads.push_back(road(1, west, 30.0));
  data.roads.push_back(road(2, {49.0, 21.7}, 90.0));
  const MemoryRoadNetwork net(data);
  const double away_m = geodesicDistanceM(west, net.frame().origin());
  ASSERT_GT(away_m, 490e3);
  ASSERT_LT(away_m, 520e3);
  // WHEN the road's bearing is read where a car 100 m along it is
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(west.lat_deg, west.lon_deg, 30.0, 100.0, lat, lon);
  std::vector<EdgeProjection> near;
  net.nearestEdges(net.frame().forward({lat, lon}), 5.0, near);
  ASSERT_FALSE(near.empty());
  const EdgeProjection* along = nullptr;
  for (const EdgeProjection& p : near) {
    if (net.edge(p.edge).forward) along = &p;
  }
  ASSERT_NE(along, nullptr);
  // THEN it is within 0.1 deg of the geodesic azimuth there, though the plane turns it by
  // about 5 deg (the meridian convergence, ~6.85 deg x sin 49 deg)
  const double geodesic_deg = radToDeg(geodesicBearingRad({lat, lon}, data.roads[0].points[1]));
  EXPECT_NEAR(radToDeg(trueBearingRad(net, *along)), geodesic_deg, 0.1);
  EXPECT_GT(std::abs(radToDeg(along->bearing_rad) - geodesic_deg), 4.0) << "the plane's own";
  // and the plane's distances are the ellipsoid's, stretched by the scale it reports
  const GridDistortion g = net.frame().distortionAt(along->snapped);
  const auto pts = net.geometry(along->edge);
  const double plane_m = std::hypot(pts[1].east_m - pts[0].east_m, pts[1].north_m - pts[0].north_m);
  EXPECT_GT(g.scale, 1.002);
  EXPECT_NEAR(plane_m / g.scale, 200.0, 0.01);
}

TEST(WideFrame, GivenAPointOnTheOriginsMeridianWhenItsDistortionIsReadThenThereIsNone) {
  const LocalFrame frame({49.0, 8.0});
  const GridDistortion g = frame.distortionAt(frame.forward({52.0, 8.0}));
  EXPECT_NEAR(g.convergence_rad, 0.0, 1e-12);
  EXPECT_NEAR(g.scale, 1.0, 1e-12);
  // east of it in the north, grid north lies clockwise of true north
  EXPECT_GT(frame.distortionAt(frame.forward({49.0, 9.0})).convergence_rad, 0.0);
}

}  // namespace
}  // namespace nav::maps
