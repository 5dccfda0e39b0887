// MapAid (fusion/map_aid.hpp) on a hand-drawn road in metres: a filter driven along it at
// 10 m/s; what the epochs say (once a second, confident, straight, GPS quiet or not), and
// when they say nothing.
#include "nav/fusion/map_aid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"

namespace nav::fusion {
namespace {

/// A two-way road due north, 2 km, and a parallel one 80 m east.
maps::MemoryRoadNetwork twoRoads() {
  test::GridDrawer g;
  g.node(1, 0.0, 0.0);
  g.node(2, 0.0, 2000.0);
  g.node(3, 80.0, 0.0);
  g.node(4, 80.0, 2000.0);
  g.road(10, {1, 2});
  g.road(20, {3, 4});
  return g.build();
}

/// Drives a filter north along road 10 (its position kept on the road's lane, 2 m right of
/// the centreline) and steps the aid at every 0.1 s.
struct Drive {
  const maps::RoadNetwork& net;
  MapAid aid;
  NavFilter filter;
  EastNorth at;
  double time_s = 0.0;

  Drive(const maps::RoadNetwork& n, const MapAidConfig& cfg = {}) : net(n), aid(n, cfg) {
    at = maps::pointAlongEdge(net, roadEdge(10), 100.0).snapped;
    at.east_m += 2.0;
    filter.startHeading(0.0, std::pow(degToRad(2.0), 2));
    filter.startPosition(at.east_m, at.north_m, 3.0);
  }
  EdgeIndex roadEdge(std::int64_t way) const { return test::forwardEdgeOf(net, way); }
  /// `seconds` of driving at `speed_mps`; returns the last epoch context seen, and counts them.
  std::optional<MapEpoch> run(double seconds, double speed_mps, int* contexts = nullptr) {
    std::optional<MapEpoch> last;
    const int steps = static_cast<int>(std::lround(seconds / 0.1));
    for (int i = 0; i < steps; ++i) {
      time_s += 0.1;
      const double d = speed_mps * 0.1;
      at.north_m += d;
      filter.startPosition(at.east_m, at.north_m, 3.0);
      aid.addMotion(d, 0.0, 0.0, at);
      if (auto e = aid.step(time_s, speed_mps, false, filter, std::nullopt, false)) {
        last = e;
        if (contexts) ++*contexts;
      }
    }
    return last;
  }
};

TEST(MapAid, GivenACarDrivingARoadWhenEpochsRunThenOncePerSecondAConfidentStraightMatchOnIt) {
  const auto net = twoRoads();
  Drive drive(net);
  int contexts = 0;
  // WHEN it drives 20 s at 10 m/s without GPS
  const std::optional<MapEpoch> e = drive.run(20.0, 10.0, &contexts);
  // THEN one epoch a second (19 or 20: the 0.1-s clock's rounding), all matched, and the last
  // is a context for the feedback aids
  EXPECT_GE(drive.aid.counters().epochs, 19u);
  EXPECT_LE(drive.aid.counters().epochs, 20u);
  EXPECT_EQ(drive.aid.counters().matched, drive.aid.counters().epochs);
  EXPECT_GE(contexts, 15);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->match.edge, drive.roadEdge(10));
  EXPECT_GE(e->match.confidence, MapAidConfig{}.min_confidence);
  EXPECT_TRUE(e->car_straight);
  EXPECT_TRUE(e->epoch_turn_known);
  EXPECT_NEAR(e->epoch_distance_m, 10.0, 1e-6);
  EXPECT_TRUE(e->gps_quiet);         // no fix: position feedback may run
  EXPECT_FALSE(e->heading_vouched);  // nothing but the filter says the heading
  EXPECT_EQ(e->history.count, 1u);
}

TEST(MapAid, GivenAGpsFixJustNowWhenAnEpochRunsThenItIsNotQuietAndTheHeadingIsVouchedFor) {
  const auto net = twoRoads();
  Drive drive(net);
  drive.run(10.0, 10.0);
  drive.aid.noteGps(drive.time_s);
  const std::optional<MapEpoch> e = drive.run(1.0, 10.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_FALSE(e->gps_quiet);
  EXPECT_TRUE(e->heading_vouched);
  // AND after gps_quiet_s without one it is quiet again
  const std::optional<MapEpoch> later = drive.run(3.0, 10.0);
  ASSERT_TRUE(later.has_value());
  EXPECT_TRUE(later->gps_quiet);
}

TEST(MapAid, GivenACrawlingCarWhenEpochsRunThenTheyMatchButGiveNoFeedback) {
  const auto net = twoRoads();
  Drive drive(net);
  int contexts = 0;
  drive.run(10.0, 1.0, &contexts);  // below MapAidConfig::min_speed_mps
  EXPECT_GE(drive.aid.counters().matched, 9u);
  EXPECT_EQ(drive.aid.counters().matched, drive.aid.counters().epochs);
  EXPECT_EQ(contexts, 0);
  EXPECT_EQ(drive.aid.counters().confident, 0u);
}

TEST(MapAid, GivenNoHeadingWhenStepsComeThenNoEpochRuns) {
  const auto net = twoRoads();
  MapAid aid(net, {});
  NavFilter f;
  f.startPosition(0.0, 100.0, 3.0);
  for (int i = 1; i <= 30; ++i) {
    EXPECT_FALSE(aid.step(0.1 * i, 10.0, false, f, std::nullopt, false).has_value());
  }
  EXPECT_EQ(aid.counters().epochs, 0u);
}

TEST(MapAid, GivenAClockResetWhenEpochsRunAgainThenTheCarIsNotStraightUntilThreeEpochsPass) {
  const auto net = twoRoads();
  Drive drive(net);
  ASSERT_TRUE(drive.run(10.0, 10.0).has_value());
  // WHEN the clock jumps (the history no longer joins the present)
  drive.aid.resetClock();
  EXPECT_FALSE(drive.aid.lastMatch().matched);
  // THEN the first three epochs after it know no straight run of the car
  for (int k = 0; k < 3; ++k) {
    const std::optional<MapEpoch> e = drive.run(1.0, 10.0);
    if (e) {
      EXPECT_FALSE(e->car_straight) << k;
    }
  }
  const std::optional<MapEpoch> e = drive.run(2.0, 10.0);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(e->car_straight);
  EXPECT_GE(drive.aid.counters().epochs, 14u);
}

}  // namespace
}  // namespace nav::fusion
