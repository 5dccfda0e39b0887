#include "nav/fusion/compass_learner.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::fusion {

void CompassLearner::start(const CompassFitPriors& priors, bool heading_prior_from_filter) {
  active_ = true;
  watching_ = false;
  priors_ = priors;
  priors_.heading = false;
  heading_prior_from_filter_ = heading_prior_from_filter;
  step_count_ = 0;
  count_ = 0;
  new_since_fit_ = 0;
  grid_at_count_ = 0;
  last_fit_s_.reset();
  last_fit_.reset();
  sectors_covered_ = 0;
}

void CompassLearner::stop() {
  active_ = false;
  watching_ = false;
  count_ = 0;
  last_fit_.reset();
}

bool CompassLearner::offer(double time_s, const Eigen::Vector2d& reading, const NavFilter& filter) {
  if (!active_) return false;
  const NavFilter::RotationMark now = filter.rotationMark();
  if (count_ > 0) {
    const KeptCompassReading& last = kept_[count_ - 1];
    const bool turned = std::abs(filter.rotationSince(last.mark)) >= degToRad(cfg_.keep_turn_deg);
    const bool waited = time_s - last.time_s >= cfg_.keep_interval_s;
    if (!turned && !waited) return false;
  } else if (heading_prior_from_filter_ && filter.headingKnown()) {
    // The heading the gyro carried into this window, at its first reading.
    priors_.heading = true;
    priors_.heading_rad = filter.state()(kTheta);
    priors_.heading_var = filter.covariance()(kTheta, kTheta);
    priors_.heading_raw_since_rad = now.raw_rad;  // a mark, turned into "since" at each fit
    priors_.heading_time_since_s = now.elapsed_s;
  }
  if (count_ == kept_.size()) thinOldest();
  dropOlderThan(time_s - cfg_.window_s);
  kept_[count_++] = {time_s, reading, now, 0};
  ++new_since_fit_;
  return true;
}

void CompassLearner::thinOldest() {
  // Every other reading of the older half goes: the window keeps its span (the bias) and its
  // turns (the ellipse), at half the density where it is oldest.
  const std::size_t half = count_ / 2;
  std::size_t out = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (i < half && i % 2 == 1) continue;
    kept_[out++] = kept_[i];
  }
  count_ = out;
  grid_at_count_ = std::min(grid_at_count_, count_);
}

void CompassLearner::dropOlderThan(double time_s) {
  std::size_t first = 0;
  while (first < count_ && kept_[first].time_s < time_s) ++first;
  if (first == 0) return;
  std::copy(kept_.begin() + static_cast<std::ptrdiff_t>(first),
            kept_.begin() + static_cast<std::ptrdiff_t>(count_), kept_.begin());
  count_ -= first;
  grid_at_count_ = std::min(grid_at_count_, count_);
  // A step with no reading left before it says nothing more.
  auto before_oldest = [this]() {
    for (std::size_t i = 0; i < count_; ++i) {
      if (kept_[i].before_steps & 1u) return true;
    }
    return false;
  };
  while (step_count_ > 0 && !before_oldest()) dropOldestStep();
}

void CompassLearner::onTurnUnknown(const NavFilter& filter) {
  if (!active_ || count_ == 0) return;
  CompassFitPriors p = priors_;
  if (last_fit_) {
    // What the window learned of the calibration and the gyro stays, as the new priors.
    const CompassFit& f = *last_fit_;
    for (int k = kFitBias; k <= kFitBiasRate; ++k) {
      p.mean(k) = f.x(k);
      p.var(k) = std::max(f.covariance(k, k), 1e-14);
    }
  }
  for (int k = kFitStep0; k < kCompassFitSize; ++k) {
    p.mean(k) = 0.0;
    p.var(k) = 1e-12;
  }
  const bool watching = watching_;
  start(p, filter.headingKnown());
  watching_ = watching;
}

void CompassLearner::dropOldestStep() {
  const double before_s = steps_[0].before_s;
  std::size_t out = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (kept_[i].time_s <= before_s) continue;
    kept_[out] = kept_[i];
    kept_[out].before_steps = static_cast<std::uint8_t>(kept_[out].before_steps >> 1);
    ++out;
  }
  count_ = out;
  grid_at_count_ = std::min(grid_at_count_, count_);
  for (int k = 0; k + 1 < step_count_; ++k) {
    steps_[k] = steps_[k + 1];
    priors_.mean.segment<2>(kFitStep0 + 2 * k) = priors_.mean.segment<2>(kFitStep0 + 2 * k + 2);
    priors_.var.segment<2>(kFitStep0 + 2 * k) = priors_.var.segment<2>(kFitStep0 + 2 * k + 2);
  }
  --step_count_;
  if (last_fit_) {
    for (int k = 0; k < step_count_; ++k) {
      last_fit_->x.segment<2>(kFitStep0 + 2 * k) = last_fit_->x.segment<2>(kFitStep0 + 2 * k + 2);
    }
  }
}

void CompassLearner::addStep(double before_s, const Eigen::Vector2d& shift) {
  if (!active_ || count_ == 0) return;
  if (step_count_ == kCompassFitMaxSteps) dropOldestStep();
  const int k = step_count_++;
  steps_[k] = {before_s};
  for (std::size_t i = 0; i < count_; ++i) {
    if (kept_[i].time_s <= before_s) kept_[i].before_steps |= static_cast<std::uint8_t>(1u << k);
  }
  // The readings before the step saw the old magnetization: new one less the shift.
  const double amp = 0.5 * (priors_.mean(kFitAmpX) + priors_.mean(kFitAmpY));
  const double sd = 0.5 * shift.norm() + 0.1 * amp;
  priors_.mean.segment<2>(kFitStep0 + 2 * k) = -shift;
  priors_.var.segment<2>(kFitStep0 + 2 * k).setConstant(sd * sd);
  if (last_fit_) {
    // The warm start: the offsets are the new ones, the step the detector's.
    last_fit_->x.segment<2>(kFitOffX) += shift;
    last_fit_->x.segment<2>(kFitStep0 + 2 * k) = -shift;
  }
  new_since_fit_ = std::max<std::size_t>(new_since_fit_, 1);
}

double CompassLearner::costOfFilterOverFit(const NavFilter& filter, const CompassFitConfig& cfg) {
  if (!last_fit_) return 0.0;
  // The profile likelihood: the fit again, its heading and calibration held at the filter's,
  // the gyro's states and the steps free (over the window the filter's bias, drift and scale
  // carry its heading back less precisely than the fit's own do).
  CompassFitProblem& p = constrained_;
  p = problem_;
  const NavVector& x = filter.state();
  constexpr double kHeld = 1e-12;
  p.priors.heading = true;
  p.priors.heading_rad = x(kTheta);
  p.priors.heading_var = kHeld;
  p.priors.heading_raw_since_rad = 0.0;
  p.priors.heading_time_since_s = 0.0;
  for (int i = kFitOffX; i <= kFitAmpY; ++i) {
    p.priors.mean(i) = x(i);  // the fit's calibration indices are the NavIndex
    p.priors.var(i) = kHeld;
  }
  CompassFitVector start = last_fit_->x;
  start(kFitTheta) = x(kTheta);
  start.segment<4>(kFitOffX) = x.segment<4>(kMagOffX);
  const CompassFit held = fitCompass(p, cfg, &start, false);
  if (!std::isfinite(held.cost)) return 0.0;
  // Both costs without the priors that differ: the held values' own prior terms (zero at
  // the held values) and the calibration's cold prior, which the filter's state need not meet.
  const double free_cost =
      compassFitCost(problem_, cfg, last_fit_->x) - compassPriorCost(problem_.priors, last_fit_->x);
  const double held_cost =
      compassFitCost(problem_, cfg, held.x) - compassPriorCost(problem_.priors, held.x);
  return held_cost - free_cost;
}

std::optional<CompassFit> CompassLearner::fitIfDue(double time_s, const NavFilter& filter,
                                                   double declination_rad, double noise_sd,
                                                   bool external_heading,
                                                   const CompassFitConfig& cfg) {
  if (!active_ || watching_ || count_ < 2 || new_since_fit_ == 0) return std::nullopt;
  if (last_fit_s_) {
    const bool turned =
        std::abs(filter.rotationSince(last_fit_mark_)) >= degToRad(cfg_.keep_turn_deg);
    const double interval = turned ? cfg_.fit_interval_s : cfg_.straight_fit_interval_s;
    if (time_s - *last_fit_s_ < interval) return std::nullopt;
  }
  // The grid (the global minimum) once per doubling of the readings: a handful per window.
  const bool grid = !last_fit_ || count_ >= 2 * grid_at_count_;
  return fit(time_s, filter, declination_rad, noise_sd, external_heading, grid, cfg);
}

std::optional<CompassFit> CompassLearner::fitNow(double time_s, const NavFilter& filter,
                                                 double declination_rad, double noise_sd,
                                                 const CompassFitConfig& cfg) {
  if (!active_ || count_ < 2) return std::nullopt;
  return fit(time_s, filter, declination_rad, noise_sd, false, true, cfg);
}

void CompassLearner::buildProblem(const NavFilter& filter, double declination_rad, double noise_sd,
                                  bool external_heading) {
  const NavFilter::RotationMark now = filter.rotationMark();
  CompassFitProblem& p = problem_;
  p.count = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    p.samples[i] = {kept_[i].reading, now.raw_rad - kept_[i].mark.raw_rad,
                    now.elapsed_s - kept_[i].mark.elapsed_s, kept_[i].before_steps};
  }
  p.declination_rad = declination_rad;
  p.noise_sd = noise_sd;
  p.priors = priors_;
  // The gyro's scale is considered at what the filter knows of it now.
  const bool scale = filter.active().gyro_scale;
  p.priors.mean(kFitScale) = scale ? filter.state()(kGyroScale) : 0.0;
  p.priors.var(kFitScale) =
      scale ? std::max(filter.covariance()(kGyroScale, kGyroScale), 1e-14) : 1e-14;
  if (external_heading && filter.headingKnown()) {
    p.priors.heading = true;
    p.priors.heading_rad = filter.state()(kTheta);
    p.priors.heading_var = filter.covariance()(kTheta, kTheta);
    p.priors.heading_raw_since_rad = 0.0;
    p.priors.heading_time_since_s = 0.0;
  } else if (p.priors.heading) {
    p.priors.heading_raw_since_rad = now.raw_rad - priors_.heading_raw_since_rad;
    p.priors.heading_time_since_s = now.elapsed_s - priors_.heading_time_since_s;
  }
}

std::optional<CompassFitVector> CompassLearner::warmStart(const NavFilter& filter) const {
  if (!last_fit_ || !last_fit_->ok) return std::nullopt;
  // The last fit, its heading carried to now by the gyro.
  const NavFilter::RotationMark now = filter.rotationMark();
  CompassFitVector x = last_fit_->x;
  const double T = now.elapsed_s - last_fit_mark_.elapsed_s;
  x(kFitTheta) = wrapPi(x(kFitTheta) + ((now.raw_rad - last_fit_mark_.raw_rad) - x(kFitBias) * T) /
                                           (1.0 + x(kFitScale)));
  x(kFitBias) += x(kFitBiasRate) * T;
  x(kFitScale) = problem_.priors.mean(kFitScale);
  return x;
}

int CompassLearner::sectorsOf(const CompassFit& fit) const {
  std::array<bool, kSectors> seen{};
  int covered = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (fit.outlier[i]) continue;
    const int s = static_cast<int>(std::floor(fit.psi_rad[i] / (kPi / 6.0))) % kSectors;
    if (!seen[s]) {
      seen[s] = true;
      ++covered;
    }
  }
  return covered;
}

std::optional<CompassFit> CompassLearner::fit(double time_s, const NavFilter& filter,
                                              double declination_rad, double noise_sd,
                                              bool external_heading, bool grid,
                                              const CompassFitConfig& cfg) {
  buildProblem(filter, declination_rad, noise_sd, external_heading);
  const std::optional<CompassFitVector> warm = warmStart(filter);
  if (grid) grid_at_count_ = count_;
  CompassFit fit = fitCompass(problem_, cfg, warm ? &*warm : nullptr, grid || !warm);
  last_fit_s_ = time_s;
  new_since_fit_ = 0;
  if (!fit.ok) return std::nullopt;
  sectors_covered_ = sectorsOf(fit);
  last_fit_ = fit;
  last_fit_mark_ = filter.rotationMark();
  return fit;
}

}  // namespace nav::fusion
