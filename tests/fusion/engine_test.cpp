// The engine's push API on simulated drives: dead reckoning, GPS gating, odometer scale,
// bad samples, time jumps, and a covariance that stays honest over hours.
#include "nav/fusion/engine.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <deque>

#include "nav/core/angles.hpp"
#include "nav/sim/sensor_models.hpp"
#include "nav/sim/urban_drive.hpp"

namespace nav::fusion {
namespace {

struct EngineRun {
  double distance_in_outage_m = 0.0;
  double end_of_outage_error_m = 0.0;
  double worst_in_outage_m = 0.0;
  double p95_error_m = 0.0;
  double heading_rms_deg = 0.0;
  std::size_t outliers_written = 0;
  Engine engine;
  explicit EngineRun(const EngineConfig& c) : engine(c) {}
};

struct Scenario {
  double duration_s = 1800.0;
  double dt_s = 0.1;
  std::uint64_t seed = 7;
  double outage_start_s = 1e9, outage_end_s = 1e9;
  sim::GyroErrorModel gyro;
  sim::CompassErrorModel compass;
  sim::OdometerErrorModel odo;  // 2 % scale error by default
  sim::GpsErrorModel gps;
  sim::UrbanDriveConfig drive;
  EngineConfig engine;
  Scenario() {
    gyro.bias_dps = 0.2;
    compass.off_x_ut = 3.0;
    compass.off_y_ut = -2.0;
    engine.compass.noise_frac = 0.01;
  }
};

std::unique_ptr<EngineRun> run(const Scenario& sc) {
  const LocalFrame frame({35.6812, 139.7671});
  sim::UrbanDrive drive(sc.drive, sc.seed);
  sim::GyroSimulator gyro(sc.gyro, sc.seed + 1);
  sim::CompassSimulator compass(sc.compass, sc.duration_s, sc.seed + 2);
  sim::OdometerSimulator odo(sc.odo, sc.seed + 3);
  sim::GpsSimulator gps(sc.gps, sc.seed + 4);
  auto r = std::make_unique<EngineRun>(sc.engine);
  Engine& e = r->engine;
  std::vector<double> errors;
  double h2 = 0.0;
  std::size_t hn = 0;
  double last_e = 0.0, last_n = 0.0;
  for (double t = sc.dt_s; t <= sc.duration_s; t += sc.dt_s) {
    const sim::TruthState& s = drive.step(sc.dt_s);
    e.pushGyro({s.time_s, gyro.measure(s.time_s, sc.dt_s, s.yaw_rate_dps)});
    e.pushSpeed({s.time_s, odo.measureSpeed(s.speed_mps), false});
    const CompassSample c = compass.measure(s.time_s, s.heading_deg);
    e.pushCompass(c);
    if (auto ge = gps.step(s.time_s)) {
      if (ge->outlier) ++r->outliers_written;
      if (s.time_s < sc.outage_start_s || s.time_s >= sc.outage_end_s) {
        e.pushGps(sim::simulatedFix(frame, s.time_s, {s.east_m, s.north_m}, s.speed_mps,
                                    s.heading_deg, *ge));
      }
    }
    const Estimate est = e.estimate();
    if (!std::isfinite(est.lat_deg)) continue;
    const EastNorth p = frame.forward({est.lat_deg, est.lon_deg});
    const double err = std::hypot(p.east_m - s.east_m, p.north_m - s.north_m);
    errors.push_back(err);
    if (s.time_s >= sc.outage_start_s && s.time_s < sc.outage_end_s) {
      r->distance_in_outage_m += std::hypot(s.east_m - last_e, s.north_m - last_n);
      r->end_of_outage_error_m = err;
      r->worst_in_outage_m = std::max(r->worst_in_outage_m, err);
    }
    last_e = s.east_m;
    last_n = s.north_m;
    if (s.time_s > 120.0) {
      const double he = wrap180Deg(est.heading_deg - s.heading_deg);
      h2 += he * he;
      ++hn;
    }
  }
  std::sort(errors.begin(), errors.end());
  r->p95_error_m = errors[errors.size() * 95 / 100];
  r->heading_rms_deg = std::sqrt(h2 / static_cast<double>(hn));
  return r;
}

/// A fix at 35 N 139 E.
GpsFix fixAt(double time_s) {
  GpsFix f;
  f.time_s = time_s;
  f.lat_deg = 35.0;
  f.lon_deg = 139.0;
  return f;
}

}  // namespace

TEST(Engine, GivenA5MinuteGpsOutageWhenDeadReckoningThenDriftUnder2PercentOfDistance) {
  Scenario sc;
  sc.outage_start_s = 900.0;
  sc.outage_end_s = 1200.0;
  const auto r = run(sc);
  const double drift = r->end_of_outage_error_m / r->distance_in_outage_m;
  std::printf(
      "[simulated] outage 900-1200 s: %.0f m driven, end error %.1f m (%.2f %%), worst "
      "%.1f m; odometer scale %.4f (truth %.4f); heading RMS %.2f deg\n",
      r->distance_in_outage_m, r->end_of_outage_error_m, 100.0 * drift, r->worst_in_outage_m,
      r->engine.estimate().odo_scale, 1.0 / 1.02, r->heading_rms_deg);
  EXPECT_GT(r->distance_in_outage_m, 1500.0);
  EXPECT_LT(drift, 0.02);
  EXPECT_NEAR(r->engine.estimate().odo_scale, 1.0 / 1.02, 0.005);
  EXPECT_LT(r->heading_rms_deg, 1.0);
}

TEST(Engine, GivenMultipathJumpsWhenGpsIsFusedThenJumpsAreRejectedAndTrackStaysTight) {
  Scenario sc;
  sc.duration_s = 900.0;
  sc.gps.outlier_probability = 0.05;
  sc.gps.outlier_m = 60.0;
  const auto r = run(sc);
  const GpsCounters pc = r->engine.diagnostics().gps;
  std::printf(
      "[simulated] %zu multipath jumps written, %zu rejected by the gate, %zu by the consensus, "
      "%zu resets; position p95 %.1f m\n",
      r->outliers_written, pc.rejected_outlier, pc.refused_inconsistent, pc.resets, r->p95_error_m);
  // A single wild fix is a one-fix level of its own: the consensus refuses it, or the gate.
  EXPECT_GE(pc.rejected_outlier + pc.refused_inconsistent, r->outliers_written * 9 / 10);
  EXPECT_EQ(pc.resets, 0u);
  EXPECT_LT(r->p95_error_m, 6.0);
}

TEST(Engine, GivenBadSamplesWhenPushedThenCountedSkippedAndEstimateStaysFinite) {
  Engine e;
  GpsFix f = fixAt(0.0);
  e.pushGps(f);
  e.pushCompass({0.0, 30.0, 0.0});
  for (int i = 1; i <= 100; ++i) e.pushGyro({0.1 * i, 0.5});
  e.pushGyro({10.1, std::nan("")});
  e.pushGyro({10.2, 5000.0});
  e.pushGyro({9.8, 0.0});  // out of order, within the tolerated disorder
  e.pushSpeed({10.2, -3.0, false});
  e.pushCompass({10.2, std::nan(""), 1.0});
  e.pushCompass({10.2, 0.0, 0.0});
  GpsFix bad = f;
  bad.lat_deg = 0.0;
  bad.lon_deg = 0.0;
  e.pushGps(bad);
  const EngineCounters c = e.diagnostics().samples;
  EXPECT_EQ(c.gyro_invalid, 2u);
  EXPECT_EQ(c.gyro_out_of_order, 1u);
  EXPECT_EQ(c.speed_invalid, 1u);
  EXPECT_EQ(c.compass_invalid, 2u);
  EXPECT_EQ(c.gps_invalid, 1u);
  EXPECT_EQ(c.skipped(), 7u);
  const Estimate est = e.estimate();
  EXPECT_TRUE(std::isfinite(est.heading_deg));
  EXPECT_NEAR(est.lat_deg, 35.0, 1e-6);
}

TEST(Engine, GivenATimeJumpWhenGyroResumesThenJumpCountedAndHeadingWidened) {
  Engine e;
  e.pushCompass({0.0, 30.0, 0.0});
  for (int i = 1; i <= 10; ++i) e.pushGyro({0.1 * i, 0.0});
  const double sd_before = e.estimate().heading_sd_deg;
  e.pushGyro({60.0, 10.0});
  EXPECT_EQ(e.diagnostics().samples.time_jumps, 1u);
  EXPECT_GT(e.estimate().heading_sd_deg, sd_before);
  EXPECT_TRUE(std::isfinite(e.estimate().heading_deg));
}

TEST(Engine, GivenTheClockStepsBackWhenGyroResumesThenAJumpIsCountedAndTheDriveGoesOn) {
  Engine e;
  GpsFix f = fixAt(0.0);
  e.pushGps(f);
  e.pushCompass({0.0, 30.0, 0.0});
  for (int i = 1; i <= 100; ++i) {
    e.pushSpeed({0.1 * i, 10.0, false});
    e.pushGyro({0.1 * i, 0.0});
  }
  const double heading_sd = e.estimate().heading_sd_deg;
  const double pos_sd = e.estimate().pos_sd_m;
  // The clock restarts at 1000 s below (a receiver reboot, a new time base).
  e.pushGyro({-990.0, 0.0});
  EXPECT_EQ(e.diagnostics().samples.time_jumps, 1u);
  EXPECT_EQ(e.diagnostics().samples.gyro_out_of_order, 0u);
  EXPECT_GT(e.estimate().heading_sd_deg, heading_sd + 10.0);  // moving: it may have turned
  EXPECT_GT(e.estimate().pos_sd_m, pos_sd + 20.0);            // and driven 10 m/s * 5 s
  // After it, samples on the new clock integrate again.
  const double before = e.diagnostics().distance_m;
  for (int i = 1; i <= 50; ++i) {
    e.pushSpeed({-990.0 + 0.1 * i, 10.0, false});
    e.pushGyro({-990.0 + 0.1 * i, 0.0});
  }
  EXPECT_EQ(e.diagnostics().samples.gyro, 151u);
  EXPECT_NEAR(e.diagnostics().distance_m - before, 50.0, 1.0);
  EXPECT_EQ(e.diagnostics().samples.skipped(), 0u);
}

TEST(Engine, GivenSensorsSlightlyOutOfOrderWhenPushedThenTheyAreUsedAndOnlyStaleOnesSkipped) {
  Engine e;
  GpsFix f = fixAt(0.0);
  e.pushGps(f);
  for (int i = 1; i <= 20; ++i) e.pushGyro({0.1 * i, 0.0});
  e.pushCompass({1.8, 30.0, 0.0});  // 0.2 s behind the gyro: used
  e.pushSpeed({1.7, 5.0, false});   // 0.3 s behind: used
  f.time_s = 1.0;                   // a fix delivered 1 s late: used
  e.pushGps(f);
  EXPECT_EQ(e.diagnostics().samples.compass, 1u);
  EXPECT_EQ(e.diagnostics().samples.speed, 1u);
  EXPECT_EQ(e.diagnostics().samples.gps, 2u);
  EXPECT_EQ(e.diagnostics().samples.stale, 0u);
  e.pushCompass({1.0, 30.0, 0.0});  // 1 s behind: stale
  f.time_s = 0.0;                   // 2 s late: stale
  e.pushGps(f);
  EXPECT_EQ(e.diagnostics().samples.stale, 2u);
  EXPECT_EQ(e.diagnostics().samples.skipped(), 2u);
}

TEST(Engine, GivenGpsFixesDeliveredLateWhenPushedThenEachIsComparedWithWhereTheCarWasThen) {
  // An urban drive, fixes without error but delivered 0.8 s after their time: applied as if
  // current they would pull the car back by speed x 0.8 s (up to 13 m at 16 m/s).
  const LocalFrame frame({35.6812, 139.7671});
  sim::UrbanDrive drive({}, 21);
  sim::GyroSimulator gyro({}, 22);
  Engine e;
  std::deque<sim::TruthState> past;
  double worst_m = 0.0, sum2 = 0.0;
  std::size_t n = 0, late_fixes = 0;
  for (int i = 1; i <= 6000; ++i) {  // 10 minutes at 10 Hz
    const sim::TruthState& s = drive.step(0.1);
    past.push_back(s);
    e.pushSpeed({s.time_s, s.speed_mps, false});
    e.pushGyro({s.time_s, gyro.measure(s.time_s, 0.1, s.yaw_rate_dps)});
    if (past.size() > 8) {  // the fix of 0.8 s ago arrives now
      const sim::TruthState& then = past.front();
      if (i % 10 == 0) {
        e.pushGps(sim::simulatedFix(frame, then.time_s, {then.east_m, then.north_m}, then.speed_mps,
                                    then.heading_deg, {0.0, 0.0, 0.0, false}));
        ++late_fixes;
      }
      past.pop_front();
    }
    if (s.time_s < 120.0) continue;
    const Estimate est = e.estimate();
    const EastNorth p = frame.forward({est.lat_deg, est.lon_deg});
    const double err = std::hypot(p.east_m - s.east_m, p.north_m - s.north_m);
    worst_m = std::max(worst_m, err);
    sum2 += err * err;
    ++n;
  }
  const double rms_m = std::sqrt(sum2 / static_cast<double>(n));
  std::printf("[simulated] %zu GPS fixes 0.8 s late: position RMS %.2f m, worst %.2f m\n",
              late_fixes, rms_m, worst_m);
  EXPECT_EQ(e.diagnostics().samples.gps, late_fixes);
  EXPECT_EQ(e.diagnostics().samples.stale, 0u);
  EXPECT_LT(rms_m, 1.0);
  EXPECT_LT(worst_m, 3.0);
}

TEST(Engine, GivenStandstillWithBiasedGyroWhenZeroRateUpdatesRunThenBiasFoundAndHeadingHeld) {
  Engine e;
  e.pushCompass({0.0, 30.0, 0.0});
  const double h0 = e.estimate().heading_deg;
  for (int i = 1; i <= 300; ++i) {
    e.pushSpeed({0.1 * i, 0.0, false});
    e.pushGyro({0.1 * i, 0.5 + 0.05 * std::sin(i * 1.7)});
  }
  EXPECT_NEAR(e.estimate().gyro_bias_dps, 0.5, 0.02);
  EXPECT_NEAR(wrap180Deg(e.estimate().heading_deg - h0), 0.0, 0.01);
}

TEST(EngineCovariance,
     GivenThreeHoursWithAnHourStandingWhenFilteredThenPStaysSymmetricPositiveAndCalibrationStill) {
  EngineConfig cfg;
  cfg.compass.noise_frac = 0.01;
  Engine f(cfg);
  sim::UrbanDrive drive({}, 3);
  sim::GyroSimulator gyro({}, 4);
  sim::CompassSimulator compass({}, 10800.0, 5);
  double min_eig = 1e9, max_asym = 0.0;
  double off_at_stop = 0.0, max_move_standing = 0.0;
  for (int i = 0; i < 108000; ++i) {
    const double t = 0.1 * (i + 1);
    const bool standing = t >= 3600.0 && t < 7200.0;
    sim::TruthState s = standing ? drive.state() : drive.step(0.1);
    if (standing) {
      s.yaw_rate_dps = 0.0;
      s.speed_mps = 0.0;
    }
    f.pushGyro({t, gyro.measure(t, 0.1, s.yaw_rate_dps)});
    f.pushSpeed({t, s.speed_mps, false});
    f.pushCompass(compass.measure(t, s.heading_deg));
    if (i % 100 == 0 && f.filter().headingKnown()) {
      const NavMatrix& P = f.filter().covariance();
      max_asym = std::max(max_asym, (P - P.transpose()).cwiseAbs().maxCoeff());
      Eigen::SelfAdjointEigenSolver<NavMatrix> es(P);
      // States not started have zero variance; every other eigenvalue stays positive.
      min_eig = std::min(min_eig, es.eigenvalues().minCoeff());
    }
    if (t == 3600.0 || i == 35999) off_at_stop = f.estimate().mag_off_x;
    if (standing) {
      max_move_standing =
          std::max(max_move_standing, std::abs(f.estimate().mag_off_x - off_at_stop));
    }
  }
  std::printf(
      "min eigenvalue %.3g, max asymmetry %.3g, offset moved %.4f uT while standing, "
      "heading sd at end %.3f deg\n",
      min_eig, max_asym, max_move_standing, f.estimate().heading_sd_deg);
  EXPECT_GE(min_eig, -1e-12);
  EXPECT_LT(max_asym, 1e-12);
  EXPECT_LT(max_move_standing, 0.05);
  EXPECT_GT(f.estimate().heading_sd_deg, 0.01);  // not collapsed
  EXPECT_LT(f.estimate().heading_sd_deg, 2.0);
}

}  // namespace nav::fusion
