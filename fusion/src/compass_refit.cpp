#include "nav/fusion/compass_refit.hpp"

#include "nav/fusion/models/compass_model.hpp"

namespace nav::fusion {

Measurement<2> keptReadingMeasurement(const NavFilter& filter, const KeptCompassReading& k,
                                      double time_s, double declination_rad, double noise_sd) {
  NavVector then = filter.state();
  then(kTheta) -= filter.rotationRad() - k.rotation_rad;
  Measurement<2> m = models::compassMeasurement(then, k.reading, declination_rad, noise_sd);
  // The rotation since is the gyro's: its bias error turns it by up to sd(b) * elapsed.
  const double bias_var = filter.covariance()(kGyroBias, kGyroBias);
  const double elapsed = time_s - k.time_s;
  const Eigen::Vector2d h_theta = m.H.col(kTheta);
  m.R += h_theta * h_theta.transpose() * (bias_var * elapsed * elapsed);
  return m;
}

CompassConsistency checkCompassConsistency(const CompassCalibration& cal, const NavFilter& filter,
                                           double time_s, double declination_rad,
                                           double noise_sd) {
  CompassConsistency c;
  const double chi2 = cal.config().consistency_chi2;
  for (std::size_t i = 0; i < cal.kept().size(); ++i) {
    const KeptCompassReading& k = cal.kept()[i];
    if (!k.used) continue;
    ++c.checked;
    const Measurement<2> m = keptReadingMeasurement(filter, k, time_s, declination_rad, noise_sd);
    const double nis = normalisedInnovation(filter.covariance(), m);
    c.outlier[i] = !(nis <= chi2);
    if (c.outlier[i]) ++c.outliers;
  }
  c.consistent = c.checked > 0 && static_cast<double>(c.outliers) <=
                                      cal.config().max_outlier_fraction *
                                          static_cast<double>(c.checked);
  return c;
}

std::size_t refitCompass(const CompassCalibration& cal, NavFilter& filter, double time_s,
                         double declination_rad, double noise_sd, double offset_sd, double amp_sd,
                         bool heading_from_compass, double gate_chi2) {
  for (NavIndex i : {kMagOffX, kMagOffY}) filter.reopenState(i, offset_sd * offset_sd);
  for (NavIndex i : {kMagAmpX, kMagAmpY}) filter.reopenState(i, amp_sd * amp_sd);
  const StateMask movable =
      heading_from_compass ? StateMask::all() : StateMask::compassCalibration();
  if (heading_from_compass) {
    // Offsets this uncertain can turn the compass heading by about offset_sd / amplitude.
    const double r = offset_sd / models::compassAmplitude(filter.state());
    filter.widen(kTheta, r * r);
  }
  std::size_t fused = 0;
  for (const KeptCompassReading& k : cal.kept()) {
    if (!k.used) continue;
    const Measurement<2> m = keptReadingMeasurement(filter, k, time_s, declination_rad, noise_sd);
    if (filter.apply(m, gate_chi2, movable).fused()) ++fused;
  }
  return fused;
}

}  // namespace nav::fusion
