#include "run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "score_print.hpp"

namespace nav::cli {
namespace {

using fusion::CompassCalibrationState;
using fusion::SignVerdict;

const char* verdictName(SignVerdict v) {
  switch (v) {
    case SignVerdict::kConfirmed:
      return "confirmed";
    case SignVerdict::kFlipped:
      return "flipped";
    case SignVerdict::kUnknown:
      break;
  }
  return "unknown";
}

/// A time of the engine's clock relative to the drive's first row, or JSON null.
nlohmann::json relTime(const std::optional<double>& t, double first_s) {
  return t ? nlohmann::json(*t - first_s) : nlohmann::json(nullptr);
}

void printHeadingAndCompass(const RunReport& r) {
  const fusion::Diagnostics& d = r.diagnostics;
  const double t0 = r.replay.first_s;
  char started[96] = "never started (no compass, GPS course or GPS motion)";
  if (d.heading_started_at_s) {
    std::snprintf(started, sizeof(started), "started at %.2f s from the %s",
                  *d.heading_started_at_s - t0, fusion::headingOriginName(d.heading_origin));
  }
  if (d.samples.compass == 0) {
    std::printf("heading: %s; no compass in the log\n", started);
    return;
  }
  char calibrated[64] = "never (not enough turning)";
  if (d.compass_calibrated_at_s) {
    std::snprintf(calibrated, sizeof(calibrated), "at %.1f s", *d.compass_calibrated_at_s - t0);
  }
  std::printf("heading: %s; compass calibrated %s\n", started, calibrated);
  const fusion::CompassCounters& c = d.compass;
  std::printf(
      "compass readings: %zu: fused %zu, calibration only %zu, held (no turn) %zu, rejected: "
      "gate %zu, magnitude %zu, disturbance %zu; magnetization changes %zu, recalibrations %zu, "
      "learning fits %zu (outliers in the last %zu), calibrations revised by them %zu\n",
      d.samples.compass, c.fused, c.calibration_only, c.held_unobservable, c.rejected_gate,
      c.rejected_magnitude, c.rejected_disturbance, c.relearned, c.recalibrations, c.learning_fits,
      c.refit_outliers, c.revisions);
}

void printGpsAndStandstill(const RunReport& r) {
  const fusion::Diagnostics& d = r.diagnostics;
  const fusion::GpsCounters& g = d.gps;
  std::printf(
      "gps: %zu fixes used, %zu withheld, %zu outliers rejected (%zu of them a receiver jump "
      "held off), %zu resets; course fused %zu, rejected %zu\n",
      g.fused, r.replay.gps_withheld, g.rejected_outlier, g.rejected_jump, g.resets, g.course_fused,
      g.course_rejected);
  if (g.speed_contradicted + g.course_contradicted > 0) {
    std::printf(
        "gps speed and course: %zu speeds and %zu courses contradicted by the fixes' own motion "
        "(not used)\n",
        g.speed_contradicted, g.course_contradicted);
  }
  std::printf(
      "gps consensus: %zu fixes refused as a jump, %zu position restarts, %zu verdicts revised "
      "with hindsight%s; %zu rows before the first position dead-reckoned back\n",
      g.refused_inconsistent, g.repositioned, r.replay.revised_fixes,
      r.replay.revised_fixes > 0 ? " (the drive replayed with them)" : "",
      r.replay.backfilled_rows);
  const fusion::StandstillCounters& s = d.standstill;
  std::printf(
      "standstill: %zu still windows (zero-rate fused %zu, rejected %zu), %zu windows at speed 0 "
      "with the car moving (rocking, creeping, turning)\n",
      s.still_windows, s.zero_rate_fused, s.zero_rate_rejected, s.moving_windows);
}

void printCalibration(const RunReport& r) {
  const Estimate& e = r.final_estimate;
  if (r.diagnostics.compass_state == CompassCalibrationState::kCalibrated) {
    std::printf(
        "calibration: gyro bias %.4f deg/s, gyro scale error %.4f, compass offset (%.3f, %.3f), "
        "semi-axes (%.3f, %.3f), odometer scale %.5f\n",
        e.gyro_bias_dps, e.gyro_scale, e.mag_off_x, e.mag_off_y, e.mag_amp_x, e.mag_amp_y,
        e.odo_scale);
  } else {
    std::printf("calibration: gyro bias %.4f deg/s, gyro scale error %.4f, odometer scale %.5f%s\n",
                e.gyro_bias_dps, e.gyro_scale, e.odo_scale,
                r.diagnostics.samples.compass == 0
                    ? ""
                    : "; compass not calibrated (its offsets and semi-axes are not observable "
                      "yet)");
  }
}

void printSamples(const RunReport& r) {
  const fusion::EngineCounters& c = r.diagnostics.samples;
  std::printf(
      "skipped samples: %zu (gyro invalid %zu, out of order %zu; compass %zu; speed %zu; "
      "odometer %zu; gps %zu; stale %zu); time jumps %zu; gyro gaps bridged %zu (%zu rows)\n",
      c.skipped(), c.gyro_invalid, c.gyro_out_of_order, c.compass_invalid, c.speed_invalid,
      c.odometer_invalid, c.gps_invalid, c.stale, c.time_jumps, c.gyro_gaps_bridged,
      c.gyro_bridged_steps);
  if (c.time_jumps > 0) {
    std::cerr << "navigator run: warning: the gyro's clock jumped " << c.time_jumps
              << " times (gaps over " << r.options.engine.time.max_time_jump_s
              << " s or steps back); the engine widened its uncertainty and went on\n";
  }
  if (c.skipped() > 0) {
    std::cerr << "navigator run: warning: " << c.skipped() << " implausible samples skipped\n";
  }
  if (r.diagnostics.distance_sensor_stuck > 0) {
    std::cerr << "navigator run: warning: the speed sensor or odometer read 0 while GPS said the "
                 "car drove ("
              << r.diagnostics.distance_sensor_stuck << " times, "
              << r.diagnostics.distance_from_gps_s << " s): the distance came from the GPS speed\n";
  }
  if (r.diagnostics.filter_recoveries > 0) {
    std::cerr << "navigator run: warning: the filter's state broke "
              << r.diagnostics.filter_recoveries
              << " times (not a number, or its covariance not positive definite) and was started "
                 "again there\n";
  }
}

void printMap(const RunReport& r) {
  const fusion::MapDiagnostics& m = r.diagnostics.map;
  if (!m.present) return;
  std::printf(
      "map: %zu matcher epochs, %zu matched; road heading fused %zu on straights and %zu on "
      "bends (rejected %zu, overconfident heading widened %zu), across-road position fused %zu "
      "(rejected %zu, held where the road disagrees with the heading %zu), turns at junctions "
      "fused %zu (rejected %zu, %zu turns seen)\n",
      m.epochs, m.matched, m.road_heading_fused, m.curve_heading_fused,
      m.road_heading_rejected + m.curve_heading_rejected, m.road_heading_widened, m.across_fused,
      m.across_rejected, m.across_held_heading_gap, m.turn_fused, m.turn_rejected,
      m.turns_detected);
}

void printTruth(const RunReport& r) {
  const TrackScorer& s = r.scores;
  const ErrorStats hs = s.heading(), ps = s.position();
  const std::string h_why = s.headingNotScored(), p_why = s.positionNotScored();
  // Without any truth column there is nothing to say; with one, an unscored figure says why.
  const bool no_truth = hs.count == 0 && ps.count == 0 &&
                        h_why == "the drive has no true_heading_deg" && s.positionTruths() == 0;
  if (no_truth) return;
  std::printf("against truth:\n");
  if (hs.count > 0) {
    std::printf("  (heading from %.0f s on", r.options.score_after_s);
    if (r.options.min_speed_mps > 0.0)
      std::printf(", at %.1f m/s or more", r.options.min_speed_mps);
    std::printf(")\n");
  }
  printErrorStats("  ", "heading error", hs, "deg", h_why);
  printErrorStats("  ", "position error", ps, "m", p_why);
  if (ps.count > 0) {
    std::printf("  position on %zu of %zu truth rows\n", ps.count, s.positionTruths());
  }
  for (const OutageDrift& d : s.outages()) printOutageDrift("  ", d);
  std::printf("  consistency (from %.0f s on):\n", r.options.consistency_after_s);
  printConsistency("  ", "heading error", s.headingConsistency());
  printConsistency("  ", "position error", s.positionConsistency());
}

nlohmann::json truthJson(const RunReport& r) { return trackScoresJson(r.scores); }

/// One aid's status record (fusion/aid_decision.hpp); times relative to the drive's start.
nlohmann::json aidJson(const fusion::AidStatus& a, double first_s) {
  auto rel = [&](double t) { return std::isfinite(t) ? nlohmann::json(t - first_s) : nullptr; };
  nlohmann::json innovation = nlohmann::json::array(), variance = nlohmann::json::array();
  for (int i = 0; i < a.dim; ++i) {
    innovation.push_back(a.innovation[i]);
    variance.push_back(a.innovation_variance[i]);
  }
  return {{"fused", a.fused_count},
          {"refused", a.refused_count},
          {"started", a.started_count},
          {"widened", a.widened_count},
          {"last", fusion::measurementStatusName(a.last)},
          {"last_at_s", rel(a.time_last_decision_s)},
          {"last_fused_at_s", rel(a.time_last_fused_s)},
          {"innovation", innovation},
          {"innovation_variance", variance},
          {"test_ratio", std::isfinite(a.test_ratio) ? nlohmann::json(a.test_ratio) : nullptr}};
}

nlohmann::json aidsJson(const fusion::AidStatuses& aids, double first_s) {
  nlohmann::json j = nlohmann::json::object();
  aids.forEach(
      [&](const char* name, const fusion::AidStatus& a) { j[name] = aidJson(a, first_s); });
  return j;
}

/// The aids that decided anything, one line each.
void printAids(const RunReport& r) {
  const double t0 = r.replay.first_s;
  r.diagnostics.aids.forEach([&](const char* name, const fusion::AidStatus& a) {
    if (!std::isfinite(a.time_last_decision_s)) return;
    std::printf("aid %-18s fused %zu, refused %zu, started %zu, widened %zu; last %s at %.1f s",
                name, a.fused_count, a.refused_count, a.started_count, a.widened_count,
                fusion::measurementStatusName(a.last), a.time_last_decision_s - t0);
    if (std::isfinite(a.test_ratio)) std::printf(" (test ratio %.2f)", a.test_ratio);
    std::printf("\n");
  });
}

nlohmann::json engineJson(const RunReport& r) {
  const fusion::Diagnostics& d = r.diagnostics;
  const double t0 = r.replay.first_s;
  const fusion::CompassCounters& c = d.compass;
  const fusion::GpsCounters& g = d.gps;
  const fusion::StandstillCounters& st = d.standstill;
  const fusion::MapDiagnostics& m = d.map;
  const Estimate& e = r.final_estimate;
  return {{"heading",
           {{"started_at_s", relTime(d.heading_started_at_s, t0)},
            {"origin", fusion::headingOriginName(d.heading_origin)},
            {"restarts_from_gps_motion", d.heading_restarts_from_gps_motion}}},
          {"compass",
           {{"readings", d.samples.compass},
            {"fused", c.fused},
            {"calibration_only", c.calibration_only},
            {"held", c.held_unobservable},
            {"rejected_gate", c.rejected_gate},
            {"rejected_magnitude", c.rejected_magnitude},
            {"rejected_disturbance", c.rejected_disturbance},
            {"relearned", c.relearned},
            {"recalibrations", c.recalibrations},
            {"learning_fits", c.learning_fits},
            {"learning_outliers", c.refit_outliers},
            {"revisions", c.revisions},
            {"state", fusion::compassStateName(d.compass_state)},
            {"calibrated_at_s", relTime(d.compass_calibrated_at_s, t0)}}},
          {"gps",
           {{"fused", g.fused},
            {"withheld", r.replay.gps_withheld},
            {"rejected_outlier", g.rejected_outlier},
            {"resets", g.resets},
            {"rejected_jump", g.rejected_jump},
            {"refused_inconsistent", g.refused_inconsistent},
            {"speed_contradicted", g.speed_contradicted},
            {"course_contradicted", g.course_contradicted},
            {"repositioned", g.repositioned},
            {"revised_with_hindsight", r.replay.revised_fixes},
            {"backfilled_rows", r.replay.backfilled_rows},
            {"course_fused", g.course_fused},
            {"course_rejected", g.course_rejected},
            {"speed_fused", g.speed_fused}}},
          {"standstill",
           {{"still_windows", st.still_windows},
            {"moving_windows", st.moving_windows},
            {"zero_rate_fused", st.zero_rate_fused},
            {"zero_rate_rejected", st.zero_rate_rejected}}},
          {"calibration",
           {{"gyro_bias_dps", e.gyro_bias_dps},
            {"gyro_scale_error", e.gyro_scale},
            {"compass_offset", {e.mag_off_x, e.mag_off_y}},
            {"compass_semi_axes", {e.mag_amp_x, e.mag_amp_y}},
            {"odometer_scale", e.odo_scale}}},
          {"samples",
           {{"gyro", d.samples.gyro},
            {"skipped", d.samples.skipped()},
            {"stale", d.samples.stale},
            {"time_jumps", d.samples.time_jumps},
            {"gyro_gaps_bridged", d.samples.gyro_gaps_bridged},
            {"gyro_bridged_rows", d.samples.gyro_bridged_steps},
            {"steps_without_gyro", d.samples.steps_without_gyro}}},
          {"filter", {{"recoveries", d.filter_recoveries}}},
          {"aids", aidsJson(d.aids, t0)},
          {"distance",
           {{"sensor_stuck", d.distance_sensor_stuck}, {"from_gps_s", d.distance_from_gps_s}}},
          {"sign_check",
           {{"gyro", verdictName(d.gyro_sign)},
            {"gyro_decided_at_s", relTime(d.gyro_sign_decided_at_s, t0)},
            {"gyro_decided_after_m", d.gyro_sign_decided_after_m},
            {"compass_axes", verdictName(d.compass_axes)}}},
          {"map", m.present ? nlohmann::json{{"epochs", m.epochs},
                                             {"matched", m.matched},
                                             {"road_heading_fused", m.road_heading_fused},
                                             {"curve_heading_fused", m.curve_heading_fused},
                                             {"across_fused", m.across_fused},
                                             {"turn_fused", m.turn_fused}}
                            : nlohmann::json(nullptr)}};
}

}  // namespace

void SignWarnings::check(const fusion::Diagnostics& d, const RunOptions& opt) {
  if (!gyro_warned_ && d.gyro_sign == SignVerdict::kFlipped) {
    gyro_warned_ = true;
    std::fprintf(stderr,
                 "navigator run: warning: the yaw rate turns the wrong way against the GPS motion "
                 "(seen after %.0f m of driving): give --gyro-sign %s\n",
                 d.gyro_sign_decided_after_m, opt.engine.gyro_sign > 0.0 ? "-1" : "1");
  }
  if (!compass_warned_ && d.compass_axes == SignVerdict::kFlipped) {
    compass_warned_ = true;
    std::fprintf(stderr,
                 "navigator run: warning: the compass turns the wrong way (against the gyro, "
                 "whose sign the GPS motion %s): its y axis points right: give --compass-axes "
                 "x,-y\n",
                 d.gyro_sign == SignVerdict::kConfirmed ? "confirms" : "corrected");
  }
}

void SignWarnings::finish(const fusion::Diagnostics& d) {
  if (compass_warned_ || gyro_warned_ || !d.compass_opposite_gyro ||
      d.gyro_sign != SignVerdict::kUnknown) {
    return;
  }
  compass_warned_ = true;
  std::fprintf(stderr,
               "navigator run: warning: the compass and the yaw rate turn opposite ways and no "
               "GPS motion told which is wrong: give --gyro-sign -1 or --compass-axes x,-y\n");
}

void printRunSummary(const RunReport& r) {
  const ReplayResult& p = r.replay;
  std::printf("navigator run: %s -> %s\n", r.options.drive_path.c_str(),
              r.options.out_path.c_str());
  std::printf("track rows: %zu (%s), %.1f s, %.1f m driven%s%s\n", r.track_rows,
              r.diagnostics.samples.steps_without_gyro > 0 ? "one per GPS fix: no gyro in the log"
                                                           : "one per gyro sample",
              p.last_s - p.first_s, r.diagnostics.distance_m,
              r.setup.state ? "; warm start from the state file" : "",
              p.smoothed_steps > 0 ? "; smoothed (forward filter and backward pass)" : "");
  std::printf("declination: %.2f deg (%s)\n", r.setup.declination_deg,
              r.setup.declination_note.c_str());
  printHeadingAndCompass(r);
  printGpsAndStandstill(r);
  printCalibration(r);
  printSamples(r);
  printMap(r);
  printAids(r);
  printTruth(r);
}

nlohmann::json runSummaryJson(const RunReport& r) {
  nlohmann::json j = engineJson(r);
  j["drive"] = r.options.drive_path;
  j["out"] = r.options.out_path;
  j["track_rows"] = r.track_rows;
  j["duration_s"] = r.replay.last_s - r.replay.first_s;
  j["distance_m"] = r.diagnostics.distance_m;
  j["warm_start"] = r.setup.state.has_value();
  j["smoothed"] = r.replay.smoothed_steps > 0;
  j["declination_deg"] = r.setup.declination_deg;
  j["declination_note"] = r.setup.declination_note;
  j["truth"] = truthJson(r);
  return j;
}

void printRunSummaryJson(const RunReport& r) { std::cout << runSummaryJson(r).dump(2) << '\n'; }

}  // namespace nav::cli
