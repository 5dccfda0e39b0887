#include "nav/mapmatch/matcher.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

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

namespace {

/// Seconds from epoch `a` to `b` (NaN without times).
double gapS(const Observation& a, const Observation& b) { return b.time_s - a.time_s; }

/// Multipath spikes: a fix far from both neighbours while they agree with each other. Only
/// between neighbours at most `max_gap_s` away in time (or untimed): across longer gaps the
/// road bends between them and the midpoint says nothing of where the car was.
std::vector<bool> findSpikes(const std::vector<Observation>& obs, double spike_sigmas,
                             double max_gap_s) {
  std::vector<bool> spike(obs.size(), false);
  for (std::size_t t = 1; t + 1 < obs.size(); ++t) {
    if (gapS(obs[t - 1], obs[t]) > max_gap_s || gapS(obs[t], obs[t + 1]) > max_gap_s) continue;
    const EastNorth& a = obs[t - 1].position;
    const EastNorth& p = obs[t].position;
    const EastNorth& b = obs[t + 1].position;
    const EastNorth mid{0.5 * (a.east_m + b.east_m), 0.5 * (a.north_m + b.north_m)};
    const double off = std::hypot(p.east_m - mid.east_m, p.north_m - mid.north_m);
    const double span = std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
    spike[t] = off > spike_sigmas * obs[t].sigma_m + 0.5 * span;
  }
  return spike;
}

/// Whether epoch `t` stands where the stop begun at `first` stands (StopConfig): the receiver's
/// speed says so, or without one the fix stays near the stop's first.
bool standsWith(const Observation& first, const Observation& t, const StopConfig& cfg) {
  if (std::isfinite(t.speed_mps)) return t.speed_mps < cfg.max_speed_mps;
  const double radius = std::max(cfg.min_radius_m, cfg.radius_sigmas * t.sigma_m);
  return std::hypot(t.position.east_m - first.position.east_m,
                    t.position.north_m - first.position.north_m) <= radius;
}

/// The weight of each epoch's emission: 1 / n for the n fixes of a stop (a receiver that
/// stands still makes one error, not n), else 1. Spikes neither join nor break a stop.
std::vector<double> stopWeights(const std::vector<Observation>& obs, const std::vector<bool>& spike,
                                const StopConfig& cfg) {
  std::vector<double> w(obs.size(), 1.0);
  if (!cfg.merge) return w;
  std::size_t t = 0;
  while (t < obs.size()) {
    if (spike[t] || (std::isfinite(obs[t].speed_mps) && !standsWith(obs[t], obs[t], cfg))) {
      ++t;
      continue;
    }
    // The stop begun at t: every fix after it that stands with it (spikes passed over).
    std::size_t k = t + 1, members = 1;
    for (; k < obs.size(); ++k) {
      if (spike[k]) continue;
      if (!standsWith(obs[t], obs[k], cfg)) break;
      ++members;
    }
    const std::size_t needed = std::isfinite(obs[t].speed_mps) ? 2 : cfg.min_fixes;
    if (members >= needed) {
      for (std::size_t i = t; i < k; ++i) {
        if (!spike[i]) w[i] = 1.0 / static_cast<double>(members);
      }
    }
    t = members > 1 ? k : t + 1;
  }
  return w;
}

/// The Viterbi decoder over a whole trace, piece by piece (a piece ends where no route links
/// two epochs). Windowed: every kSettleEvery epochs it looks back for the newest epoch that
/// every surviving path passes through; the decisions up to there are final (the best path at
/// the end passes through it too), so they are written out and their candidates freed. Memory
/// then follows the window, not the trace, and the result is the full decoder's.
class OfflineDecoder {
 public:
  OfflineDecoder(const maps::RoadNetwork& net, const std::vector<Observation>& obs,
                 const MatchConfig& cfg)
      : net_(net), obs_(obs), cfg_(cfg), cand_(obs.size()), hmm_(net, cfg) {
    res_.epochs.resize(obs.size());
  }

  MatchResult run() {
    const std::vector<bool> spike = findSpikes(obs_, cfg_.spikes.sigmas, cfg_.spikes.max_gap_s);
    const std::vector<double> weight = stopWeights(obs_, spike, cfg_.stop);
    std::optional<std::size_t> prev;
    for (std::size_t t = 0; t < obs_.size(); ++t) {
      if (spike[t]) {
        ++res_.spikes;
        ++res_.unmatched;
        continue;
      }
      hmm_.findCandidates(obs_[t], prev ? gapS(obs_[*prev], obs_[t]) : kUnknown, cand_[t]);
      for (Candidate& c : cand_[t]) c.emission *= weight[t];
      if (!cand_[t].empty()) {
        ++held_;
        res_.window_peak_epochs = std::max(res_.window_peak_epochs, held_);
      }
      const bool far = cand_[t].empty() || (cand_[t].size() == 1 && cand_[t][0].offroad);
      if (far) ++res_.unmatched;  // far from every road: off the road, or skipped without it
      if (cand_[t].empty()) continue;
      const Link link = prev ? linkEpochs(*prev, t) : Link::kNone;
      if (link == Link::kNone) {
        HmmStepper::start(cand_[t]);
      } else {
        HmmStepper::normalise(cand_[t]);
      }
      piece_epochs_.push_back(t);
      prev = t;
      if (piece_epochs_.size() - decided_ >= kSettleEvery) settleConverged();
    }
    if (prev) closePiece(*prev);
    return std::move(res_);
  }

 private:
  /// Links epoch `t` to the last matched one, `prev`; closes the piece when nothing links.
  Link linkEpochs(std::size_t prev, std::size_t t) {
    const Observation& a = obs_[prev];
    const Observation& b = obs_[t];
    // Distance the car moved: its odometer over the steps since the last matched epoch, else
    // the straight line; its turn: the gyro's, when every step has one.
    double moved =
        std::hypot(b.position.east_m - a.position.east_m, b.position.north_m - a.position.north_m);
    bool odometer = true;
    double odo = 0.0, turn = 0.0;
    for (std::size_t k = prev + 1; k <= t; ++k) {
      odometer = odometer && std::isfinite(obs_[k].distance_since_prev_m);
      if (odometer) odo += obs_[k].distance_since_prev_m;
      turn += obs_[k].turn_since_prev_rad;  // NaN if any step has none
    }
    if (odometer) moved = odo;
    const Link link = hmm_.link(a, b, moved, odometer, turn, cand_[prev], cand_[t]);
    if (link == Link::kBacktrack) ++res_.backtracks;
    if (link == Link::kUTurn) ++res_.uturns;
    if (hmm_.lastLinkOverBudget()) ++res_.over_budget;
    if (link == Link::kNone) {
      ++res_.breaks;
      closePiece(prev);
    }
    return link;
  }

  /// Decodes the piece that ends at epoch `last` and appends it to the result.
  void closePiece(std::size_t last) {
    if (piece_epochs_.empty()) return;
    int best = -1;
    double best_score = kNegInf;
    for (std::size_t j = 0; j < cand_[last].size(); ++j) {
      if (cand_[last][j].score > best_score) {
        best_score = cand_[last][j].score;
        best = static_cast<int>(j);
      }
    }
    decide(piece_epochs_.size() - 1, best);
    // The route: shortest paths between consecutive matched epochs; a stay off the road
    // breaks it (the car left the network there and came back).
    RouteDecisions route(cfg_.off_road.break_min_epochs);
    for (std::size_t t : piece_epochs_) {
      const MatchedEpoch& m = res_.epochs[t];
      if (m.offroad) route.offRoad();
      if (m.matched) route.onRoad({m.edge, m.offset_m, false, kUnknown, obs_[t].time_s});
    }
    const double jitter = std::max(cfg_.transition.backtrack_tolerance_m,
                                   2.0 * cfg_.candidates.min_search_radius_m / 5.0);
    for (RoutePiece& rp :
         routeThrough(net_, route.points(), jitter,
                      cfg_.transition.route_factor * 1e4 + cfg_.transition.route_slack_m)) {
      res_.pieces.push_back(std::move(rp));
    }
    std::vector<Candidate>().swap(cand_[last]);  // the piece is done: its last epoch too
    --held_;
    piece_epochs_.clear();
    decided_ = 0;
  }

  /// Epochs of the piece from index `k` (candidate `best`) back to the first undecided one
  /// take their decision; the candidates of those before `k` are freed.
  void decide(std::size_t k, int best) {
    const int piece = static_cast<int>(res_.pieces.size());
    const std::size_t first = decided_;
    for (std::size_t i = k + 1; i-- > first && best >= 0;) {
      const std::size_t t = piece_epochs_[i];
      const Candidate& c = cand_[t][static_cast<std::size_t>(best)];
      matchEpoch(t, c, piece);
      best = c.back;
    }
    for (std::size_t i = first; i < k; ++i) {
      std::vector<Candidate>().swap(cand_[piece_epochs_[i]]);
      --held_;
    }
    decided_ = k + 1;  // epoch k keeps its candidates: the next epochs point into them
  }

  /// Looks back (at most kMaxLookBack epochs) for the newest epoch all surviving paths share.
  void settleConverged() {
    const std::size_t n = piece_epochs_.size();
    alive_.clear();
    const std::vector<Candidate>& newest = cand_[piece_epochs_[n - 1]];
    for (std::size_t j = 0; j < newest.size(); ++j) {
      if (newest[j].score != kNegInf) alive_.push_back(static_cast<int>(j));
    }
    const std::size_t stop = n > kMaxLookBack ? std::max(decided_, n - kMaxLookBack) : decided_;
    for (std::size_t k = n - 1; k > stop && !alive_.empty(); --k) {
      const std::vector<Candidate>& here = cand_[piece_epochs_[k]];
      back_.clear();
      for (int j : alive_) {
        const int b = here[static_cast<std::size_t>(j)].back;
        if (b >= 0 && std::find(back_.begin(), back_.end(), b) == back_.end()) back_.push_back(b);
      }
      if (back_.size() == 1) {
        if (k - 1 >= decided_) decide(k - 1, back_[0]);
        return;
      }
      alive_.swap(back_);
    }
  }

  void matchEpoch(std::size_t t, const Candidate& c, int piece) {
    MatchedEpoch& m = res_.epochs[t];
    m.candidates = cand_[t].size();
    if (c.offroad) {
      m.offroad = true;
      ++res_.offroad;
      return;
    }
    m.matched = true;
    m.edge = c.proj.edge;
    m.offset_m = c.proj.offset_m;
    m.snapped = c.proj.snapped;
    m.distance_m = c.proj.distance_m;
    m.bearing_rad = c.proj.bearing_rad;
    double norm = kNegInf;
    for (const Candidate& o : cand_[t]) norm = logSumExp(norm, o.forward);
    m.confidence = std::exp(c.forward - norm);
    m.piece = piece;
  }

  const maps::RoadNetwork& net_;
  const std::vector<Observation>& obs_;
  const MatchConfig& cfg_;
  std::vector<std::vector<Candidate>> cand_;
  HmmStepper hmm_;
  MatchResult res_;
  std::vector<std::size_t> piece_epochs_;
  std::size_t decided_ = 0;  ///< piece_epochs_[0, decided_) have their final match
  std::size_t held_ = 0;     ///< epochs whose candidates are held
  std::vector<int> alive_, back_;
  static constexpr std::size_t kSettleEvery = 32;
  static constexpr std::size_t kMaxLookBack = 4096;
};

}  // namespace

MatchResult matchTrace(const maps::RoadNetwork& net, const std::vector<Observation>& obs,
                       const MatchConfig& cfg) {
  return OfflineDecoder(net, obs, cfg).run();
}

}  // namespace nav::mapmatch
