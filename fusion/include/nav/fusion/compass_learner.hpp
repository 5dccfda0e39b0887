#pragma once
/// @file compass_learner.hpp
/// Learning the compass calibration from a cold start (or again, after it was lost): the
/// readings since learning began are kept, thinned to one per 2 deg of turn or per second,
/// and fitted all at once (compass_fit.hpp) every second. The fit is the heading filter's
/// estimate while learning: its heading, bias, gyro scale and calibration, with its
/// covariance, are what the filter carries (so the heading's sd is the fit's, which knows how
/// little readings at one heading say), and each new reading can revise what the earlier ones
/// decided (a burst taken for the field, a wrong basin of the ellipse). Learning completes when
/// the fit's own covariance says the calibration is known and the readings cover enough of
/// the circle; the paper's EKF (eqs. 18-19) then goes on from the fit, and the learner keeps
/// watching: it fits the readings every few seconds more, so that a calibration completed on
/// readings a burst had corrupted (one turn through a passing lorry) is put right once more
/// turns disagree with it, instead of the EKF refusing every good reading after it. A change of
/// body magnetization the disturbance detector adopts is a step of the fit's model, sized by
/// the fit (compass_fit.hpp).
///
/// Real-time rules: fixed storage, no allocation, no exceptions. A fit costs tens of
/// microseconds (a few hundred readings); it runs once a second while learning only.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "nav/core/settings.hpp"
#include "nav/fusion/compass_fit.hpp"
#include "nav/fusion/nav_filter.hpp"

namespace nav::fusion {

struct CompassLearnerConfig {
  double keep_turn_deg = 2.0;    ///< a reading is kept once the car has turned this far ...
  double keep_interval_s = 1.0;  ///< ... or this long after the last kept one
  /// Readings older than this leave the window: over longer spans the gyro's bias wanders
  /// further than its drift rate (the fit's model) follows.
  double window_s = 900.0;
  double fit_interval_s = 1.0;  ///< at most one fit per this long while learning
  /// While learning on a straight (no turn since the last fit) the fits wait this long: the
  /// readings add only the bias there.
  double straight_fit_interval_s = 5.0;
  double fit_sd_inflation = 1.0;  ///< the fit's sds are carried this many times larger
  /// At a decision of the EKF (a magnetization change, a calibration taken for lost), the
  /// watching fit and the EKF disagree beyond this (chi-square of heading and calibration,
  /// 5 dof, 99.9 %) and the readings refuse the EKF's state by more than this (twice the log
  /// likelihood ratio of the fit over the EKF): the EKF is put on the fit ...
  double watch_gate_chi2 = 20.5;
  /// ... and their headings differ beyond this (1 dof, 99.9 %) ...
  double watch_heading_chi2 = 10.8;

  /// Its `--config` keys: each field by its name, a group's with its name and a dot first
  /// (fusion/config_keys.hpp).
  template <class V>
  void visitSettings(V& v) {
    NAV_SETTING(v, keep_turn_deg);
    NAV_SETTING(v, keep_interval_s);
    NAV_SETTING(v, window_s);
    NAV_SETTING(v, fit_interval_s);
    NAV_SETTING(v, straight_fit_interval_s);
    NAV_SETTING(v, fit_sd_inflation);
    NAV_SETTING(v, watch_gate_chi2);
    NAV_SETTING(v, watch_heading_chi2);
  }
};

/// A reading kept while learning, with the gyro's clock at it.
struct KeptCompassReading {
  double time_s = 0.0;
  Eigen::Vector2d reading = Eigen::Vector2d::Zero();
  NavFilter::RotationMark mark;
  std::uint8_t before_steps = 0;  ///< bit k: kept before step k
};

class CompassLearner {
 public:
  static constexpr int kSectors = 12;  ///< heading sectors of 30 deg, for the coverage

  explicit CompassLearner(const CompassLearnerConfig& cfg = {}) : cfg_(cfg) {}

  /// Starts a window with these priors (the readings before are forgotten). With
  /// `heading_prior_from_filter`, the heading the filter has at the first kept reading is a
  /// prior of the fit (a relearn while the gyro carries the heading).
  void start(const CompassFitPriors& priors, bool heading_prior_from_filter);
  void stop();
  bool active() const { return active_; }
  /// Learning completed: the learner goes on keeping readings, and fits them when a decision
  /// of the EKF asks for a second opinion (fitNow).
  void watch() { watching_ = true; }
  bool watching() const { return watching_; }

  /// Offers a reading: kept (true) when the car has turned or time has passed since the last.
  bool offer(double time_s, const Eigen::Vector2d& reading, const NavFilter& filter);
  /// The gyro's turn over the last step is unknown (a gap): the rotation marks no longer tell
  /// the heading of the kept readings. The window starts again, the filter's heading its prior.
  void onTurnUnknown(const NavFilter& filter);
  /// The body magnetization changed by about `shift` after `before_s` (the detector's
  /// estimate): a step of the fit's model for the readings kept until then, sized by the fit
  /// with the detector's value as its prior.
  void addStep(double before_s, const Eigen::Vector2d& shift);

  /// Fits the kept readings when a fit is due (new readings and fit_interval_s since the last).
  /// `external_heading`: another reference steers the heading; the filter's heading now is then
  /// the fit's heading prior. Returns the fit (also kept as last()).
  std::optional<CompassFit> fitIfDue(double time_s, const NavFilter& filter, double declination_rad,
                                     double noise_sd, bool external_heading,
                                     const CompassFitConfig& cfg);
  /// The fit now, whatever the intervals (the watching fit, for a decision), the global grid
  /// included.
  std::optional<CompassFit> fitNow(double time_s, const NavFilter& filter, double declination_rad,
                                   double noise_sd, const CompassFitConfig& cfg);

  /// How strongly the last fit's readings refuse the filter's heading and calibration: the
  /// robust cost of the best fit with those held at the filter's values (the gyro's states and
  /// the steps free), less the free fit's (the readings' terms only). Call right after a fit.
  double costOfFilterOverFit(const NavFilter& filter, const CompassFitConfig& cfg);

  /// 30-deg sectors of magnetic heading that inlying readings of the last fit cover.
  int sectorsCovered() const { return sectors_covered_; }
  std::size_t keptCount() const { return count_; }
  const std::optional<CompassFit>& last() const { return last_fit_; }
  const CompassLearnerConfig& config() const { return cfg_; }

 private:
  void thinOldest();
  std::optional<CompassFit> fit(double time_s, const NavFilter& filter, double declination_rad,
                                double noise_sd, bool external_heading, bool grid,
                                const CompassFitConfig& cfg);
  /// problem_ from the kept readings, seen from the filter's clock now.
  void buildProblem(const NavFilter& filter, double declination_rad, double noise_sd,
                    bool external_heading);
  /// The last fit carried to now, if there is one.
  std::optional<CompassFitVector> warmStart(const NavFilter& filter) const;
  /// 30-deg sectors the fit's inlying readings cover.
  int sectorsOf(const CompassFit& fit) const;
  /// Drops the readings kept before `time_s`.
  void dropOlderThan(double time_s);
  /// Drops the readings before the oldest step, and the step (room for a new one).
  void dropOldestStep();

  CompassLearnerConfig cfg_;
  bool active_ = false;
  bool watching_ = false;
  CompassFitPriors priors_;
  struct Step {
    double before_s;
  };
  std::array<Step, kCompassFitMaxSteps> steps_{};
  int step_count_ = 0;
  bool heading_prior_from_filter_ = false;
  std::array<KeptCompassReading, kCompassFitCapacity> kept_{};
  std::size_t count_ = 0;
  std::size_t new_since_fit_ = 0;
  std::size_t grid_at_count_ = 0;  ///< readings at the last grid search (one per doubling)
  std::optional<double> last_fit_s_;
  std::optional<CompassFit> last_fit_;
  NavFilter::RotationMark last_fit_mark_;
  int sectors_covered_ = 0;
  CompassFitProblem problem_;      ///< the last fit's problem (fixed storage, reused)
  CompassFitProblem constrained_;  ///< scratch for costOfFilterOverFit
};

}  // namespace nav::fusion
