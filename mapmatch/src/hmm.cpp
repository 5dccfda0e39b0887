#include "hmm.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"

namespace nav::mapmatch::detail {

double logSumExp(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double m = std::max(a, b);
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

HmmStepper::HmmStepper(const maps::RoadNetwork& net, const MatchConfig& cfg)
    : net_(net), cfg_(cfg), router_(net) {
  found_.reserve(256);
  targets_.reserve(cfg.max_candidates);
  dist_.reserve(cfg.max_candidates);
  route_.edges.reserve(256);
}

void HmmStepper::findCandidates(const Observation& o, std::vector<Candidate>& out) {
  out.clear();
  const double radius =
      std::min(cfg_.search_radius_m, std::max(5.0 * o.sigma_m, cfg_.min_search_radius_m));
  net_.nearestEdges(o.position, radius, found_);
  const double hsd =
      std::isfinite(o.heading_sd_rad) ? o.heading_sd_rad : degToRad(cfg_.heading_sd_deg);
  // Emission (log): Gaussian in the distance to the road, and in the difference between the
  // observed heading and the road's bearing in the direction of travel.
  auto emission = [&](const maps::EdgeProjection& p) {
    const double z = p.distance_m / o.sigma_m;
    double e = -0.5 * z * z;
    if (o.gps && net_.edge(p.edge).tunnel) e -= cfg_.tunnel_penalty;
    if (std::isfinite(o.heading_rad)) {
      const double dh = wrapPi(o.heading_rad - p.bearing_rad) / hsd;
      e += -0.5 * dh * dh;
    }
    return e;
  };
  const auto better = [&](const maps::EdgeProjection& a, const maps::EdgeProjection& b) {
    return emission(a) > emission(b);
  };
  const std::size_t keep = std::min(found_.size(), cfg_.max_candidates);
  std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(keep),
                    found_.end(), better);
  for (std::size_t i = 0; i < keep; ++i) {
    Candidate c;
    c.proj = found_[i];
    c.emission = emission(found_[i]);
    out.push_back(c);
  }
}

bool HmmStepper::relax(const Candidate& p, int i, Candidate& c, double route_m, double moved_m,
                       double beta, double turn_rad, double extra_cost) {
  // Transition (log): the route on the network against the distance the car moved and, with a
  // gyro, the road's change of bearing against the car's change of heading.
  double trans = -std::abs(route_m - moved_m) / beta - extra_cost;
  if (std::isfinite(turn_rad)) {
    const double road_turn = wrapPi(c.proj.bearing_rad - p.proj.bearing_rad);
    trans += -std::abs(wrapPi(road_turn - turn_rad)) / degToRad(cfg_.turn_scale_deg);
  }
  const double s = p.score + trans + c.emission;
  if (s > c.score) {
    c.score = s;
    c.back = i;
  }
  c.forward = logSumExp(c.forward, p.forward + trans + c.emission);
  return true;
}

Link HmmStepper::link(const Observation& a, const Observation& b, double moved_m, bool odometer,
                      double turn_rad, const std::vector<Candidate>& prev,
                      std::vector<Candidate>& cur) {
  for (Candidate& c : cur) {
    c.score = kNegInf;
    c.forward = kNegInf;
    c.back = -1;
  }
  const double straight =
      std::hypot(b.position.east_m - a.position.east_m, b.position.north_m - a.position.north_m);
  const double beta = odometer ? cfg_.odometer_beta_m : cfg_.beta_m;
  double bound = cfg_.route_factor * moved_m + cfg_.route_slack_m;
  if (std::isfinite(a.time_s) && std::isfinite(b.time_s) && b.time_s > a.time_s) {
    bound = std::min(
        bound, std::max(cfg_.max_speed_mps * (b.time_s - a.time_s), straight + cfg_.route_slack_m));
  }
  targets_.clear();
  for (const Candidate& c : cur) targets_.push_back({c.proj.edge, c.proj.offset_m});
  dist_.assign(targets_.size(), 0.0);
  auto forward_pass = [&](double extra_cost) {
    bool any = false;
    for (std::size_t i = 0; i < prev.size(); ++i) {
      if (prev[i].score == kNegInf) continue;
      router_.routeToMany({prev[i].proj.edge, prev[i].proj.offset_m}, targets_, bound, dist_);
      for (std::size_t j = 0; j < cur.size(); ++j) {
        if (std::isfinite(dist_[j])) {
          any = relax(prev[i], static_cast<int>(i), cur[j], dist_[j], moved_m, beta, turn_rad,
                      extra_cost) ||
                any;
        }
      }
    }
    return any;
  };
  const bool forward = forward_pass(0.0);
  // Standstill jitter: a fix a few metres behind the last one has no forward route short
  // enough. Link it backwards rather than break, loop round the block, or take the jitter for
  // a drive the other way: every candidate that got no forward link gets a backward one.
  const double tol = std::max(cfg_.backtrack_tolerance_m, 2.0 * b.sigma_m);
  bool any = false;
  for (Candidate& c : cur) {
    if (c.score != kNegInf) continue;
    for (std::size_t i = 0; i < prev.size(); ++i) {
      if (prev[i].score == kNegInf) continue;
      if (router_.route({c.proj.edge, c.proj.offset_m}, {prev[i].proj.edge, prev[i].proj.offset_m},
                        tol, route_)) {
        any = relax(prev[i], static_cast<int>(i), c, route_.distance_m, moved_m, beta, kUnknown,
                    cfg_.backtrack_penalty_per_m * route_.distance_m) ||
              any;
      }
    }
  }
  if (forward) return Link::kForward;
  if (any) return Link::kBacktrack;
  // A U-turn at an intersection, penalised, before giving up on the piece.
  router_.setAllowUTurns(true);
  any = forward_pass(cfg_.uturn_penalty);
  router_.setAllowUTurns(false);
  return any ? Link::kUTurn : Link::kNone;
}

void HmmStepper::start(std::vector<Candidate>& cur) {
  for (Candidate& c : cur) {
    c.score = c.emission;
    c.forward = c.emission;
    c.back = -1;
  }
  normalise(cur);
}

void HmmStepper::normalise(std::vector<Candidate>& cur) {
  double top = kNegInf, norm = kNegInf;
  for (const Candidate& c : cur) {
    top = std::max(top, c.score);
    norm = logSumExp(norm, c.forward);
  }
  for (Candidate& c : cur) {
    if (c.score != kNegInf) c.score -= top;
    if (c.forward != kNegInf) c.forward -= norm;
  }
}

}  // namespace nav::mapmatch::detail
