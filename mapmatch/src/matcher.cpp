#include "nav/mapmatch/matcher.hpp"

#include <algorithm>
#include <cmath>

#include "hmm.hpp"
#include "nav/core/angles.hpp"
#include "nav/mapmatch/route_output.hpp"
#include "nav/maps/router.hpp"

namespace nav::mapmatch {

using detail::Candidate;
using detail::HmmStepper;
using detail::kNegInf;
using detail::Link;
using detail::logSumExp;

void deriveCourses(std::vector<Observation>& obs, const CourseFromFixes& cfg) {
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (std::isfinite(obs[i].heading_rad)) continue;
    const std::size_t a = i > 0 ? i - 1 : i;
    const std::size_t b = i + 1 < obs.size() ? i + 1 : i;
    if (a == b || !std::isfinite(obs[a].time_s) || !std::isfinite(obs[b].time_s) ||
        obs[b].time_s - obs[a].time_s > 2.0 * cfg.max_gap_s) {
      continue;
    }
    const double de = obs[b].position.east_m - obs[a].position.east_m;
    const double dn = obs[b].position.north_m - obs[a].position.north_m;
    if (std::hypot(de, dn) < cfg.min_displacement_m) continue;
    obs[i].heading_rad = std::atan2(de, dn);
    obs[i].heading_sd_rad = degToRad(cfg.sd_deg);
  }
}

MatchResult matchTrace(const maps::RoadNetwork& net, const std::vector<Observation>& obs,
                       const MatchConfig& cfg) {
  MatchResult res;
  res.epochs.resize(obs.size());
  std::vector<std::vector<Candidate>> cand(obs.size());
  HmmStepper hmm(net, cfg);

  // Decodes the piece that ends at epoch `last` and appends it to the result.
  std::vector<std::size_t> piece_epochs;
  auto closePiece = [&](std::size_t last) {
    if (piece_epochs.empty()) return;
    int best = -1;
    double best_score = kNegInf;
    for (std::size_t j = 0; j < cand[last].size(); ++j) {
      if (cand[last][j].score > best_score) {
        best_score = cand[last][j].score;
        best = static_cast<int>(j);
      }
    }
    const int piece = static_cast<int>(res.pieces.size());
    for (std::size_t k = piece_epochs.size(); k-- > 0 && best >= 0;) {
      const std::size_t t = piece_epochs[k];
      const Candidate& c = cand[t][static_cast<std::size_t>(best)];
      MatchedEpoch& m = res.epochs[t];
      m.matched = true;
      m.edge = c.proj.edge;
      m.offset_m = c.proj.offset_m;
      m.snapped = c.proj.snapped;
      m.distance_m = c.proj.distance_m;
      m.bearing_rad = c.proj.bearing_rad;
      m.candidates = cand[t].size();
      double norm = kNegInf;
      for (const Candidate& o : cand[t]) norm = logSumExp(norm, o.forward);
      m.confidence = std::exp(c.forward - norm);
      m.piece = piece;
      best = c.back;
    }
    // The route: shortest paths between consecutive matched epochs.
    std::vector<RoutePoint> points;
    for (std::size_t t : piece_epochs)
      points.push_back({res.epochs[t].edge, res.epochs[t].offset_m, false});
    const double jitter = std::max(cfg.backtrack_tolerance_m, 2.0 * cfg.min_search_radius_m / 5.0);
    for (RoutePiece& rp :
         routeThrough(net, points, jitter, cfg.route_factor * 1e4 + cfg.route_slack_m)) {
      res.pieces.push_back(std::move(rp));
    }
    piece_epochs.clear();
  };

  // Multipath spikes: a fix far from both neighbours while they agree with each other.
  std::vector<bool> spike(obs.size(), false);
  for (std::size_t t = 1; t + 1 < obs.size(); ++t) {
    const EastNorth& a = obs[t - 1].position;
    const EastNorth& p = obs[t].position;
    const EastNorth& b = obs[t + 1].position;
    const EastNorth mid{0.5 * (a.east_m + b.east_m), 0.5 * (a.north_m + b.north_m)};
    const double off = std::hypot(p.east_m - mid.east_m, p.north_m - mid.north_m);
    const double span = std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
    spike[t] = off > cfg.spike_sigmas * obs[t].sigma_m + 0.5 * span;
  }

  std::size_t prev_t = 0;
  bool have_prev = false;
  for (std::size_t t = 0; t < obs.size(); ++t) {
    if (spike[t]) {
      ++res.spikes;
      ++res.unmatched;
      continue;
    }
    hmm.findCandidates(obs[t], cand[t]);
    if (cand[t].empty()) {
      ++res.unmatched;  // far from every road: skipped, the piece goes on past it
      continue;
    }
    Link link = Link::kNone;
    if (have_prev) {
      const Observation& a = obs[prev_t];
      const Observation& b = obs[t];
      // Distance the car moved: its odometer over the steps since the last matched epoch, else
      // the straight line; its turn: the gyro's, when every step has one.
      double moved = std::hypot(b.position.east_m - a.position.east_m,
                                b.position.north_m - a.position.north_m);
      bool odometer = true;
      double odo = 0.0, turn = 0.0;
      for (std::size_t k = prev_t + 1; k <= t; ++k) {
        if (!std::isfinite(obs[k].distance_since_prev_m))
          odometer = false;
        else
          odo += obs[k].distance_since_prev_m;
        turn += obs[k].turn_since_prev_rad;  // NaN if any step has none
      }
      if (odometer) moved = odo;
      link = hmm.link(a, b, moved, odometer, turn, cand[prev_t], cand[t]);
      if (link == Link::kBacktrack) ++res.backtracks;
      if (link == Link::kUTurn) ++res.uturns;
      if (link == Link::kNone) {
        ++res.breaks;
        closePiece(prev_t);
      }
    }
    if (link == Link::kNone) {
      HmmStepper::start(cand[t]);
    } else {
      HmmStepper::normalise(cand[t]);
    }
    piece_epochs.push_back(t);
    prev_t = t;
    have_prev = true;
  }
  if (have_prev) closePiece(prev_t);
  return res;
}

}  // namespace nav::mapmatch
