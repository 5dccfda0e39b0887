// The measurement models, the process model and the one Kalman update, each checked on its own:
// every Jacobian against finite differences of its prediction, the sparse transition against
// finite differences of the propagation and against the dense F P F^T + Q, and kalmanUpdate
// against the textbook dense update.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "nav/core/angles.hpp"
#include "nav/fusion/kalman_update.hpp"
#include "nav/fusion/models/across_road_model.hpp"
#include "nav/fusion/models/compass_model.hpp"
#include "nav/fusion/models/gps_position_model.hpp"
#include "nav/fusion/models/gps_speed_model.hpp"
#include "nav/fusion/models/heading_model.hpp"
#include "nav/fusion/models/position_offset_model.hpp"
#include "nav/fusion/models/road_tangent_model.hpp"
#include "nav/fusion/models/zero_rate_model.hpp"
#include "nav/fusion/process_model.hpp"

namespace nav::fusion {
namespace {

/// A plausible state away from every special value: heading 37 deg, bias 0.2 deg/s, the body's
/// magnetization (4, -6) uT, semi-axes 31 and 27 uT, scale errors of a percent, a position.
NavVector someState() {
  NavVector x = NavVector::Zero();
  x(kTheta) = degToRad(37.0);
  x(kGyroBias) = degToRad(0.2);
  x(kMagOffX) = 4.0;
  x(kMagOffY) = -6.0;
  x(kMagAmpX) = 31.0;
  x(kMagAmpY) = 27.0;
  x(kGyroScale) = 0.01;
  x(kGyroBiasRate) = degToRad(1e-3);
  x(kEast) = 120.0;
  x(kNorth) = -45.0;
  x(kOdoScale) = 1.02;
  x(kGpsBiasEast) = 3.0;
  x(kGpsBiasNorth) = -2.0;
  x(kCourseOffset) = degToRad(0.8);
  return x;
}

/// dh/dx by central differences of `h` at `x`; angle rows (`wrap`) are differenced wrapped.
template <int M>
NavJacobian<M> numericJacobian(
    const std::function<Eigen::Matrix<double, M, 1>(const NavVector&)>& h, const NavVector& x,
    bool wrap = false) {
  NavJacobian<M> J;
  for (int j = 0; j < kNavStateSize; ++j) {
    const double step = 1e-6 * std::max(1.0, std::abs(x(j)));
    NavVector a = x, b = x;
    a(j) += step;
    b(j) -= step;
    Eigen::Matrix<double, M, 1> d = h(a) - h(b);
    if (wrap) {
      for (int i = 0; i < M; ++i) d(i) = wrapPi(d(i));
    }
    J.col(j) = d / (2.0 * step);
  }
  return J;
}

template <int M>
void expectJacobian(const NavJacobian<M>& analytic, const NavJacobian<M>& numeric,
                    const char* model) {
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < kNavStateSize; ++j) {
      EXPECT_NEAR(analytic(i, j), numeric(i, j), 1e-6 * std::max(1.0, std::abs(numeric(i, j))))
          << model << ": dh" << i << "/dx" << j;
    }
  }
}

using Scalar = Eigen::Matrix<double, 1, 1>;
Scalar scalar(double v) { return Scalar::Constant(v); }

}  // namespace

TEST(MeasurementModels, GivenTheCompassModelOfEqs18And19WhenDifferencedThenHMatches) {
  const NavVector x = someState();
  const double dec = degToRad(-7.4);
  const auto h = [&](const NavVector& s) { return models::compassPrediction(s, dec); };
  expectJacobian<2>(models::compassJacobian(x, dec), numericJacobian<2>(h, x), "compass");
  // The inverse of eq. 3 reads back the magnetic heading of a reading the model predicts.
  const Eigen::Vector2d z = models::compassPrediction(x, dec);
  EXPECT_NEAR(wrapPi(models::compassMagneticHeading(x, z) - (x(kTheta) - dec)), 0.0, 1e-9);
  EXPECT_NEAR(models::compassNormalisedRadius(x, z), 1.0, 1e-9);
  const Measurement<2> m = models::compassMeasurement(x, z + Eigen::Vector2d(0.5, -0.25), dec, 0.3);
  EXPECT_NEAR(m.innovation(0), 0.5, 1e-12);
  EXPECT_NEAR(m.innovation(1), -0.25, 1e-12);
}

TEST(MeasurementModels, GivenHeadingCourseAndRoadTangentModelsWhenDifferencedThenHMatches) {
  const NavVector x = someState();
  expectJacobian<1>(
      models::headingJacobian(),
      numericJacobian<1>([](const NavVector& s) { return scalar(models::headingPrediction(s)); }, x,
                         true),
      "heading");
  expectJacobian<1>(
      models::courseJacobian(),
      numericJacobian<1>([](const NavVector& s) { return scalar(models::coursePrediction(s)); }, x,
                         true),
      "course");
  models::RoadTangent road;
  road.on_road = {100.0, -40.0};
  road.bearing_rad = degToRad(30.0);
  road.curvature_rad_per_m = 1.0 / 150.0;
  expectJacobian<1>(
      models::roadTangentJacobian(road),
      numericJacobian<1>(
          [&](const NavVector& s) { return scalar(models::roadTangentPrediction(s, road)); }, x,
          true),
      "road tangent");
  // A course 350 deg against a reading of 10 deg: the innovation is wrapped, +20 deg.
  NavVector y = x;
  y(kTheta) = degToRad(350.0);
  y(kCourseOffset) = 0.0;
  EXPECT_NEAR(radToDeg(models::courseMeasurement(y, degToRad(10.0), 0.1).innovation(0)), 20.0,
              1e-9);
}

TEST(MeasurementModels, GivenPositionModelsWhenDifferencedThenHMatches) {
  const NavVector x = someState();
  expectJacobian<2>(
      models::gpsPositionJacobian(),
      numericJacobian<2>([](const NavVector& s) { return models::gpsPositionPrediction(s); }, x),
      "gps position");
  expectJacobian<2>(
      models::positionJacobian(),
      numericJacobian<2>([](const NavVector& s) { return models::positionPrediction(s); }, x),
      "position offset");
  const EastNorth on_road{110.0, -50.0};
  const double b = degToRad(63.0);
  expectJacobian<1>(
      models::acrossRoadJacobian(b),
      numericJacobian<1>(
          [&](const NavVector& s) { return scalar(models::acrossRoadPrediction(s, on_road, b)); },
          x),
      "across road");
  // 10 m due east of a road running north is 10 m right of it.
  NavVector y = x;
  y(kEast) = 10.0;
  y(kNorth) = 3.0;
  EXPECT_NEAR(models::acrossRoadPrediction(y, {0.0, 0.0}, 0.0), 10.0, 1e-12);
  // The fix sees the position plus the correlated GPS error.
  EXPECT_NEAR(models::gpsPositionPrediction(x)(0), 123.0, 1e-12);
}

TEST(MeasurementModels, GivenZeroRateAndGpsSpeedModelsWhenDifferencedThenHMatches) {
  const NavVector x = someState();
  expectJacobian<1>(
      models::zeroRateJacobian(),
      numericJacobian<1>([](const NavVector& s) { return scalar(models::zeroRatePrediction(s)); },
                         x),
      "zero rate");
  expectJacobian<1>(
      models::gpsSpeedJacobian(12.0),
      numericJacobian<1>(
          [](const NavVector& s) { return scalar(models::gpsSpeedPrediction(s, 12.0)); }, x),
      "gps speed");
  EXPECT_NEAR(models::gpsSpeedPrediction(x, 10.0), 10.2, 1e-12);
}

TEST(ProcessModel, GivenOneGyroStepWhenThePropagationIsDifferencedThenTheSparseFMatches) {
  const NavVector x0 = someState();
  MotionStep step;
  step.dt_s = 0.1;
  step.yaw_rate_rad_s = degToRad(12.0);
  step.distance_m = 1.4;
  ActiveStates active;
  active.heading = active.position = active.compass = true;
  const ProcessConfig cfg;
  NavVector x = x0;
  const Propagation p = propagate(x, step, active, cfg, 25.0);
  const NavMatrix F = p.F.dense();
  for (int j = 0; j < kNavStateSize; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(j)));
    NavVector a = x0, b = x0;
    a(j) += h;
    b(j) -= h;
    propagate(a, step, active, cfg, 25.0);
    propagate(b, step, active, cfg, 25.0);
    for (int i = 0; i < kNavStateSize; ++i) {
      EXPECT_NEAR(F(i, j), (a(i) - b(i)) / (2.0 * h), 1e-6) << "dF" << i << "/dx" << j;
    }
  }
  // Eq. 4 inverted: the true rate of a reading.
  EXPECT_NEAR(trueYawRate(x0, step.yaw_rate_rad_s),
              (step.yaw_rate_rad_s - x0(kGyroBias)) / (1.0 + x0(kGyroScale)), 1e-15);
}

TEST(ProcessModel, GivenACovarianceWhenPropagatedSparselyThenItEqualsTheDenseFPFtPlusQ) {
  NavMatrix A = NavMatrix::Random();
  NavMatrix P = A * A.transpose() + NavMatrix::Identity();
  NavVector x = someState();
  MotionStep step;
  step.dt_s = 0.1;
  step.yaw_rate_rad_s = degToRad(-20.0);
  step.distance_m = 1.2;
  ActiveStates active;
  active.heading = active.position = active.compass = true;
  const Propagation p = propagate(x, step, active, ProcessConfig{}, 25.0);
  NavMatrix Q = p.Q.diagonal.asDiagonal();
  Q.block<2, 2>(kEast, kEast) += p.Q.position;
  const NavMatrix F = p.F.dense();
  const NavMatrix expected = F * P * F.transpose() + Q;
  propagateCovariance(P, p);
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(KalmanUpdate, GivenATwoDimensionalMeasurementWhenUpdatedThenTheTextbookJosephUpdate) {
  const NavMatrix A = NavMatrix::Random();
  NavMatrix P = A * A.transpose() + 0.5 * NavMatrix::Identity();
  NavVector x = someState();
  Measurement<2> m = models::compassMeasurement(x, Eigen::Vector2d(20.0, 5.0), 0.1, 0.5);
  // Textbook: K = P H^T S^-1, x + K y, (I - K H) P (I - K H)^T + K R K^T.
  const Eigen::Matrix2d S = m.H * P * m.H.transpose() + m.R;
  const Eigen::Matrix<double, kNavStateSize, 2> K = P * m.H.transpose() * S.inverse();
  const NavVector x_expected = x + K * m.innovation;
  const NavMatrix IKH = NavMatrix::Identity() - K * m.H;
  const NavMatrix P_expected = IKH * P * IKH.transpose() + K * m.R * K.transpose();
  const UpdateResult r = kalmanUpdate(x, P, m, kNoGate);
  ASSERT_TRUE(r.fused());
  EXPECT_NEAR(r.nis, m.innovation.dot(S.inverse() * m.innovation), 1e-9);
  EXPECT_LT((x - x_expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((P - P_expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(KalmanUpdate, GivenAnInnovationBeyondTheGateWhenUpdatedThenRejectedAndNothingMoves) {
  NavMatrix P = NavMatrix::Identity() * 1e-4;
  NavVector x = someState();
  const NavVector x0 = x;
  const NavMatrix P0 = P;
  const Measurement<1> m = models::headingMeasurement(x, x(kTheta) + 0.5, 0.01);
  const UpdateResult r = kalmanUpdate(x, P, m, 10.8);
  EXPECT_EQ(r.outcome, UpdateOutcome::kRejectedGate);
  EXPECT_GT(r.nis, 10.8);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
  // A non-finite measurement is refused outright.
  Measurement<1> bad = m;
  bad.innovation(0) = std::nan("");
  EXPECT_EQ(kalmanUpdate(x, P, bad, kNoGate).outcome, UpdateOutcome::kRejectedSingular);
}

TEST(KalmanUpdate, GivenAMaskWhenUpdatedThenOnlyTheMaskedStatesMoveAndPStaysPositive) {
  const NavMatrix A = NavMatrix::Random();
  NavMatrix P = A * A.transpose() + 0.5 * NavMatrix::Identity();
  NavVector x = someState();
  const NavVector x0 = x;
  const Measurement<2> m = models::compassMeasurement(x, Eigen::Vector2d(20.0, 5.0), 0.1, 0.5);
  const StateMask calibration = StateMask::of({kMagOffX, kMagOffY, kMagAmpX, kMagAmpY});
  ASSERT_TRUE(kalmanUpdate(x, P, m, kNoGate, calibration).fused());
  for (int i = 0; i < kNavStateSize; ++i) {
    if (!calibration.contains(i)) {
      EXPECT_EQ(x(i), x0(i)) << "state " << i;
    }
  }
  EXPECT_NE(x(kMagOffX), x0(kMagOffX));
  const Eigen::SelfAdjointEigenSolver<NavMatrix> eig(P);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

}  // namespace nav::fusion
