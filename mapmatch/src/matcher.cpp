#include "nav/mapmatch/matcher.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/maps/router.hpp"

namespace nav::mapmatch {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Candidate {
  maps::EdgeProjection proj;
  double emission = 0.0;     ///< log
  double score = kNegInf;    ///< Viterbi log score
  double forward = kNegInf;  ///< forward log probability (for the posterior)
  int back = -1;
};

double logSumExp(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double m = std::max(a, b);
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

void findCandidates(const maps::RoadNetwork& net, const Observation& o, const MatchConfig& cfg,
                    std::vector<maps::EdgeProjection>& buf, std::vector<Candidate>& out) {
  out.clear();
  const double radius =
      std::min(cfg.search_radius_m, std::max(5.0 * o.sigma_m, cfg.min_search_radius_m));
  net.nearestEdges(o.position, radius, buf);
  std::sort(buf.begin(), buf.end(),
            [](const auto& a, const auto& b) { return a.distance_m < b.distance_m; });
  const double hsd =
      std::isfinite(o.heading_sd_rad) ? o.heading_sd_rad : degToRad(cfg.heading_sd_deg);
  for (const auto& p : buf) {
    Candidate c;
    c.proj = p;
    const double z = p.distance_m / o.sigma_m;
    c.emission = -0.5 * z * z;
    if (std::isfinite(o.heading_rad)) {
      const double dh = wrapPi(o.heading_rad - p.bearing_rad) / hsd;
      c.emission += -0.5 * dh * dh;
    }
    out.push_back(c);
  }
  // Keep the best by emission: with a heading, the right direction of a two-way road wins.
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.emission > b.emission; });
  if (out.size() > cfg.max_candidates) out.resize(cfg.max_candidates);
}

}  // namespace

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
  std::vector<maps::EdgeProjection> buf;
  maps::Router router(net);
  std::vector<maps::EdgePosition> targets;
  std::vector<double> dist;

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
    // The route: shortest paths between consecutive matched epochs. An epoch a little behind
    // the last one (standstill jitter) adds nothing: the car did not drive a loop.
    RoutePiece rp;
    maps::RouteResult route;
    const MatchedEpoch* ref = nullptr;
    for (std::size_t t : piece_epochs) {
      const MatchedEpoch& m = res.epochs[t];
      if (!ref) {
        rp.edges.push_back(m.edge);
        rp.start_offset_m = m.offset_m;
        rp.end_offset_m = m.offset_m;
        ref = &m;
        continue;
      }
      const double tol = std::max(cfg.backtrack_tolerance_m, 2.0 * obs[t].sigma_m);
      const bool behind =
          (m.edge == ref->edge && m.offset_m < ref->offset_m &&
           ref->offset_m - m.offset_m <= tol) ||
          (m.edge != ref->edge &&
           router.route({m.edge, m.offset_m}, {ref->edge, ref->offset_m}, tol, route));
      if (behind) continue;
      const double far = cfg.route_factor * 1e4 + cfg.route_slack_m;
      if (!router.route({ref->edge, ref->offset_m}, {m.edge, m.offset_m}, far, route)) {
        router.setAllowUTurns(true);  // the decoder linked these with a U-turn
        router.route({ref->edge, ref->offset_m}, {m.edge, m.offset_m}, far, route);
        router.setAllowUTurns(false);
      }
      for (std::size_t i = 1; i < route.edges.size(); ++i) rp.edges.push_back(route.edges[i]);
      rp.end_offset_m = m.offset_m;
      ref = &m;
    }
    res.pieces.push_back(std::move(rp));
    piece_epochs.clear();
  };

  std::size_t prev_t = 0;
  bool have_prev = false;
  for (std::size_t t = 0; t < obs.size(); ++t) {
    findCandidates(net, obs[t], cfg, buf, cand[t]);
    if (cand[t].empty()) {
      ++res.unmatched;  // far from every road: skipped, the piece goes on past it
      continue;
    }
    bool linked = false;
    if (have_prev) {
      const Observation& a = obs[prev_t];
      const Observation& b = obs[t];
      const double straight = std::hypot(b.position.east_m - a.position.east_m,
                                         b.position.north_m - a.position.north_m);
      // Distance the car moved: its odometer over the steps since the last matched epoch.
      double moved = straight;
      bool odometer = true;
      double odo = 0.0;
      for (std::size_t k = prev_t + 1; k <= t; ++k) {
        if (!std::isfinite(obs[k].distance_since_prev_m))
          odometer = false;
        else
          odo += obs[k].distance_since_prev_m;
      }
      if (odometer) moved = odo;
      const double beta = odometer ? cfg.odometer_beta_m : cfg.beta_m;
      double bound = cfg.route_factor * moved + cfg.route_slack_m;
      if (std::isfinite(a.time_s) && std::isfinite(b.time_s) && b.time_s > a.time_s) {
        bound = std::min(bound, std::max(cfg.max_speed_mps * (b.time_s - a.time_s),
                                         straight + cfg.route_slack_m));
      }
      targets.clear();
      for (const Candidate& c : cand[t]) targets.push_back({c.proj.edge, c.proj.offset_m});
      dist.assign(targets.size(), 0.0);
      for (std::size_t i = 0; i < cand[prev_t].size(); ++i) {
        const Candidate& p = cand[prev_t][i];
        if (p.score == kNegInf) continue;
        router.routeToMany({p.proj.edge, p.proj.offset_m}, targets, bound, dist);
        for (std::size_t j = 0; j < cand[t].size(); ++j) {
          if (!std::isfinite(dist[j])) continue;
          const double trans = -std::abs(dist[j] - moved) / beta;
          Candidate& c = cand[t][j];
          const double s = p.score + trans + c.emission;
          if (s > c.score) {
            c.score = s;
            c.back = static_cast<int>(i);
          }
          c.forward = logSumExp(c.forward, p.forward + trans + c.emission);
          linked = true;
        }
      }
      if (!linked) {
        // Standstill jitter: a fix a few metres behind the last one on a one-way road has no
        // forward route short enough. Link it backwards rather than break (or loop round).
        const double tol = std::max(cfg.backtrack_tolerance_m, 2.0 * b.sigma_m);
        for (std::size_t j = 0; j < cand[t].size(); ++j) {
          Candidate& c = cand[t][j];
          for (std::size_t i = 0; i < cand[prev_t].size(); ++i) {
            const Candidate& p = cand[prev_t][i];
            if (p.score == kNegInf) continue;
            maps::RouteResult back;
            if (!router.route({c.proj.edge, c.proj.offset_m}, {p.proj.edge, p.proj.offset_m}, tol,
                              back)) {
              continue;
            }
            const double trans = -std::abs(back.distance_m - moved) / beta;
            const double sc = p.score + trans + c.emission;
            if (sc > c.score) {
              c.score = sc;
              c.back = static_cast<int>(i);
            }
            c.forward = logSumExp(c.forward, p.forward + trans + c.emission);
            linked = true;
          }
        }
        if (linked) ++res.backtracks;
      }
      if (!linked) {
        // A U-turn at an intersection, penalised, before giving up on the piece.
        router.setAllowUTurns(true);
        for (std::size_t i = 0; i < cand[prev_t].size(); ++i) {
          const Candidate& p = cand[prev_t][i];
          if (p.score == kNegInf) continue;
          router.routeToMany({p.proj.edge, p.proj.offset_m}, targets, bound, dist);
          for (std::size_t j = 0; j < cand[t].size(); ++j) {
            if (!std::isfinite(dist[j])) continue;
            const double trans = -std::abs(dist[j] - moved) / beta - cfg.uturn_penalty;
            Candidate& c = cand[t][j];
            const double sc = p.score + trans + c.emission;
            if (sc > c.score) {
              c.score = sc;
              c.back = static_cast<int>(i);
            }
            c.forward = logSumExp(c.forward, p.forward + trans + c.emission);
            linked = true;
          }
        }
        router.setAllowUTurns(false);
        if (linked) ++res.uturns;
      }
      if (!linked) {
        ++res.breaks;
        closePiece(prev_t);
      }
    }
    if (!linked) {
      for (Candidate& c : cand[t]) {
        c.score = c.emission;
        c.forward = c.emission;
        c.back = -1;
      }
    } else {
      // Keep scores in range: subtract the best (Viterbi and forward alike).
      double top = kNegInf, norm = kNegInf;
      for (const Candidate& c : cand[t]) {
        top = std::max(top, c.score);
        norm = logSumExp(norm, c.forward);
      }
      for (Candidate& c : cand[t]) {
        if (c.score != kNegInf) c.score -= top;
        if (c.forward != kNegInf) c.forward -= norm;
      }
    }
    piece_epochs.push_back(t);
    prev_t = t;
    have_prev = true;
  }
  if (have_prev) closePiece(prev_t);
  return res;
}

}  // namespace nav::mapmatch
