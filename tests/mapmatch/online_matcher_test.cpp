// The online matcher: same model as the offline one, bounded memory, decisions now and at a lag.
#include "nav/mapmatch/online_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../maps/grid.hpp"
#include "nav/core/angles.hpp"
#include "nav/gps/fix_quality.hpp"
#include "nav/gps/trace.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/osm_import.hpp"
#include "run_command.hpp"
#include "trace_observations.hpp"

namespace nav::mapmatch {
namespace {
using test::dataPath;

std::vector<Observation> kubickaObservations(const maps::RoadNetwork& net) {
  return test::observationsOf(gps::readGpsTrace(dataPath("kubicka/00000000.gpx")), net);
}

const maps::MemoryRoadNetwork& kubicka() {
  static const maps::MemoryRoadNetwork net = [] {
    maps::OsmImportStats stats;
    return maps::MemoryRoadNetwork(
        maps::importOsm(dataPath("kubicka/derived_00000000.osm.pbf"), {}, stats));
  }();
  return net;
}
}  // namespace

TEST(OnlineMatcher,
     GivenTheKubickaDriveWhenMatchedOnlineThenLaggedAndFilteredDecisionsAgreeWithOffline) {
  const auto& net = kubicka();
  const auto obs = kubickaObservations(net);
  const MatchResult offline = matchTrace(net, obs);
  const std::size_t lag = 5;
  OnlineMatcher online(net, {}, lag);
  std::vector<OnlineMatch> now;
  std::vector<OnlineMatch> later;
  for (const Observation& o : obs) {
    now.push_back(online.push(o));
    later.push_back(online.lagged());
  }
  std::size_t same_now = 0, same_lagged = 0, compared_now = 0, compared_lagged = 0;
  // Map back the lagged decisions: the epoch `lag` matched epochs before.
  std::vector<std::size_t> matched_epochs;
  for (std::size_t t = 0; t < obs.size(); ++t) {
    if (now[t].matched) matched_epochs.push_back(t);
    if (now[t].matched && offline.epochs[t].matched) {
      ++compared_now;
      same_now += net.edge(now[t].edge).road == net.edge(offline.epochs[t].edge).road;
    }
    if (later[t].matched && matched_epochs.size() > lag) {
      const std::size_t src = matched_epochs[matched_epochs.size() - 1 - lag];
      if (offline.epochs[src].matched) {
        ++compared_lagged;
        same_lagged += later[t].edge == offline.epochs[src].edge;
      }
    }
  }
  const double now_rate = static_cast<double>(same_now) / static_cast<double>(compared_now);
  const double lag_rate = static_cast<double>(same_lagged) / static_cast<double>(compared_lagged);
  std::printf(
      "[kubicka online] filtered: same road as offline %.4f of %zu; lag %zu: same edge "
      "%.4f of %zu\n",
      now_rate, compared_now, lag, lag_rate, compared_lagged);
  EXPECT_GT(compared_lagged, 1400u);
  EXPECT_GE(now_rate, 0.97);
  EXPECT_GE(lag_rate, 0.995);
}

TEST(OnlineMatcher, GivenConfidenceWhenBinnedAgainstTheOfflineMatchThenItIsCalibrated) {
  // The offline match of this drive reaches route accuracy 1.000, so it stands in for the
  // truth of each epoch. A calibrated confidence: among epochs reported at confidence c, a
  // fraction about c (or more) is right; the ambiguous flag marks the doubtful ones.
  const auto& net = kubicka();
  const auto obs = kubickaObservations(net);
  const MatchResult offline = matchTrace(net, obs);
  OnlineMatcher online(net);
  std::size_t hi_n = 0, hi_ok = 0, lo_n = 0, lo_ok = 0, amb_n = 0;
  double sum_conf = 0.0, sum_ok = 0.0;
  for (std::size_t t = 0; t < obs.size(); ++t) {
    const OnlineMatch& m = online.push(obs[t]);
    if (!m.matched || !offline.epochs[t].matched) continue;
    const bool ok = net.edge(m.edge).road == net.edge(offline.epochs[t].edge).road;
    sum_conf += m.confidence;
    sum_ok += ok ? 1.0 : 0.0;
    amb_n += m.ambiguous;
    if (m.confidence >= 0.9) {
      ++hi_n;
      hi_ok += ok;
    } else {
      ++lo_n;
      lo_ok += ok;
    }
  }
  const double n = static_cast<double>(hi_n + lo_n);
  std::printf(
      "[kubicka confidence] mean confidence %.3f vs fraction right %.3f; >= 0.9: %zu "
      "epochs, %.3f right; < 0.9: %zu epochs, %.3f right; ambiguous %zu\n",
      sum_conf / n, sum_ok / n, hi_n, static_cast<double>(hi_ok) / static_cast<double>(hi_n), lo_n,
      lo_n ? static_cast<double>(lo_ok) / static_cast<double>(lo_n) : 0.0, amb_n);
  EXPECT_GE(static_cast<double>(hi_ok) / static_cast<double>(hi_n), 0.98);
  EXPECT_NEAR(sum_conf / n, sum_ok / n, 0.05);
}

TEST(OnlineMatcher, GivenAForkThatGpsCannotSplitWhenTheGyroSaysLeftThenTheLeftBranchIsMatched) {
  // A road splits into two branches 20 degrees either side; fixes run down the middle.
  test::GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 0, 200);
  g.node(3, -70, 400);  // left branch, bearing -19 deg
  g.node(4, 70, 400);   // right branch, bearing +19 deg
  g.road(10, {1, 2});
  g.road(11, {2, 3});
  g.road(12, {2, 4});
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o0 = net.geometry(*test::edgeOf(net, 10, 1))[0];
  auto run = [&](double turn_deg) {
    OnlineMatcher m(net, {}, 0);
    OnlineMatch last;
    for (int i = 0; i <= 14; ++i) {
      Observation o;
      o.time_s = i;
      o.sigma_m = 10.0;
      o.position = {o0.east_m, o0.north_m + 20.0 * i};  // straight on: between the branches
      o.distance_since_prev_m = i == 0 ? kUnknown : 20.0;
      o.turn_since_prev_rad = i == 11 ? degToRad(turn_deg) : 0.0;
      last = m.push(o);
    }
    return last;
  };
  EXPECT_EQ(run(-19.3).way_id.value(), 11);
  EXPECT_EQ(run(19.3).way_id.value(), 12);
}

}  // namespace nav::mapmatch

namespace nav::mapmatch {
namespace {

/// Where the ramp is `along_m` past the split at `split` (it leaves at `angle_rad` right of east).
EastNorth onRamp(const EastNorth& split, double along_m, double angle_rad) {
  return {split.east_m + along_m * std::cos(angle_rad),
          split.north_m - along_m * std::sin(angle_rad)};
}

}  // namespace

// Issue 12's motorway exit: a one-lane motorway_link leaves a one-way motorway at a shallow
// angle (3 deg). GIVEN a car on the ramp at 25 m/s with 1-Hz fixes on it (sigma 5 m), its
// odometer and its gyro's turn at the split, the fixes 3 m off across the road WHEN matched
// online THEN the ramp is the match within two fixes of the point where the roads are 10 m
// apart, and stays so; and the lagged decision (the route output's) follows.
TEST(OnlineMatcher, GivenAShallowRampSplitWhenTheCarTakesItThenTheRampIsMatchedWithinTwoFixes) {
  const double angle = degToRad(3.0);
  test::GridDrawer g;
  g.node(1, 0, 0);
  g.node(2, 400, 0);
  g.node(3, 1400, 0);
  const EastNorth far = onRamp({400, 0}, 1000.0, angle);
  g.node(4, far.east_m, far.north_m);
  g.road(100, {1, 2}, maps::Oneway::kForward, maps::RoadClass::kMotorway);  // split at 2,
  g.road(101, {2, 3}, maps::Oneway::kForward, maps::RoadClass::kMotorway);  // as import does
  g.road(200, {2, 4}, maps::Oneway::kForward, maps::RoadClass::kMotorwayLink);
  const maps::MemoryRoadNetwork net = g.build();
  const EastNorth o = net.geometry(*test::edgeOf(net, 100, 1))[0];
  OnlineMatcher m(net);
  const double speed = 25.0;
  const double separated_at_m = 10.0 / std::tan(angle);  // 191 m past the split
  int first_ramp_fix = -1, ten_m_fix = -1;
  for (int k = 0; k < 30; ++k) {
    const double s = 100.0 + speed * k;  // distance along the route from node 1
    Observation obs;
    obs.time_s = k;
    const EastNorth p = s <= 400.0 ? EastNorth{s, 0.0} : onRamp({400, 0}, s - 400.0, angle);
    const double noise_m = 3.0 * std::sin(1.7 * k);  // across the road, deterministic
    obs.position = {o.east_m + p.east_m, o.north_m + p.north_m + noise_m};
    obs.sigma_m = 5.0;
    obs.heading_rad = s <= 400.0 ? kPi / 2 : kPi / 2 + angle;
    obs.heading_sd_rad = degToRad(3.0);
    obs.distance_since_prev_m = k == 0 ? kUnknown : speed;
    const double before = 100.0 + speed * (k - 1);
    obs.turn_since_prev_rad = k > 0 && before <= 400.0 && s > 400.0 ? angle : 0.0;
    const OnlineMatch r = m.push(obs);
    ASSERT_TRUE(r.matched) << "fix " << k;
    const bool ramp = net.edge(r.edge).way_id.value() == 200;
    if (s > 400.0 + separated_at_m && ten_m_fix < 0) ten_m_fix = k;
    if (ramp && first_ramp_fix < 0) first_ramp_fix = k;
    if (first_ramp_fix >= 0) {
      EXPECT_TRUE(ramp) << "fix " << k << " went back to the motorway";
    }
  }
  ASSERT_GE(ten_m_fix, 0);
  ASSERT_GE(first_ramp_fix, 0) << "never matched to the ramp";
  std::printf("[shallow ramp] roads 10 m apart at fix %d; ramp matched from fix %d\n", ten_m_fix,
              first_ramp_fix);
  EXPECT_LE(first_ramp_fix, ten_m_fix + 2);
  ASSERT_TRUE(m.lagged().matched);
  EXPECT_EQ(net.edge(m.lagged().edge).way_id.value(), 200) << "the route output keeps the motorway";
}

}  // namespace nav::mapmatch
