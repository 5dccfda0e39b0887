#include "hmm.hpp"

#include <algorithm>
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/mapmatch/hmm_model.hpp"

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
  targets_.reserve(maxCandidates());
  dist_.reserve(maxCandidates());
  route_.edges.reserve(256);
}

std::size_t HmmStepper::maxCandidates() const {
  return 2 * cfg_.candidates.max_candidates + (cfg_.off_road.sigmas > 0.0 ? 1 : 0);
}

void HmmStepper::findCandidates(const Observation& o, double gap_s, std::vector<Candidate>& out) {
  out.clear();
  const double radius = std::min(cfg_.candidates.search_radius_m,
                                 std::max(5.0 * o.sigma_m, cfg_.candidates.min_search_radius_m));
  net_.nearestEdges(o.position, radius, found_);
  const auto emission = [&](const maps::EdgeProjection& p) {
    const maps::EdgeInfo& edge = net_.edge(p.edge);
    return emissionLogLikelihood(o, p, edge.tunnel, cfg_, edge.lanes);
  };
  const auto better = [&](const maps::EdgeProjection& a, const maps::EdgeProjection& b) {
    return emission(a) > emission(b);
  };
  // Long gaps: the car may be on any of more roads near the fix (not a fixed k).
  std::size_t k = cfg_.candidates.max_candidates;
  if (cfg_.candidates.extra_candidate_every_s > 0.0 && std::isfinite(gap_s) && gap_s > 1.0) {
    k +=
        std::min(cfg_.candidates.max_candidates,
                 static_cast<std::size_t>((gap_s - 1.0) / cfg_.candidates.extra_candidate_every_s));
  }
  const std::size_t keep = std::min(found_.size(), k);
  std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(keep),
                    found_.end(), better);
  for (std::size_t i = 0; i < keep; ++i) {
    Candidate c;
    c.proj = found_[i];
    c.emission = emission(found_[i]);
    out.push_back(c);
  }
  if (cfg_.off_road.sigmas > 0.0) {
    Candidate off;
    off.offroad = true;
    off.proj.snapped = o.position;
    off.proj.bearing_rad = o.heading_rad;
    off.emission = offroadEmissionLogLikelihood(o, cfg_);
    out.push_back(off);
  }
}

void HmmStepper::accumulate(const Candidate& p, int i, Candidate& c, double transition) {
  const double s = p.score + transition + c.emission;
  if (s > c.score) {
    c.score = s;
    c.back = i;
  }
  c.forward = logSumExp(c.forward, p.forward + transition + c.emission);
}

double HmmStepper::routeBoundM(const Observation& a, const Observation& b, double moved_m,
                               bool odometer) const {
  const double straight =
      std::hypot(b.position.east_m - a.position.east_m, b.position.north_m - a.position.north_m);
  double bound = cfg_.transition.route_factor * moved_m + cfg_.transition.route_slack_m;
  if (std::isfinite(a.time_s) && std::isfinite(b.time_s) && b.time_s > a.time_s) {
    const double by_time = std::max(cfg_.transition.max_speed_mps * (b.time_s - a.time_s),
                                    straight + cfg_.transition.route_slack_m);
    // The odometer's distance bounds the route; the straight line does not: over a long gap
    // the car may have driven round an interchange's loop far longer than twice it. Then the
    // time at the top speed bounds it (and the plausible speed per road class weighs it).
    bound = odometer ? std::min(bound, by_time) : std::max(bound, by_time);
  }
  return bound;
}

bool HmmStepper::forwardPass(const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                             const Motion& motion, const maps::RouteOptions& options,
                             double extra_cost, double jitter_m) {
  bool any = false;
  for (std::size_t i = 0; i < prev.size(); ++i) {
    if (prev[i].score == kNegInf || prev[i].offroad) continue;
    if (budgeted_ && budget_left_ == 0) {
      over_budget_ = true;
      break;
    }
    maps::RouteOptions budgeted = options;
    if (budgeted_) budgeted.max_settled = budget_left_;
    router_.routeToMany({prev[i].proj.edge, prev[i].proj.offset_m}, targets_, budgeted, dist_);
    if (budgeted_) {
      budget_left_ -= std::min(budget_left_, router_.lastSettled());
      over_budget_ = over_budget_ || router_.lastHitBudget();
    }
    for (std::size_t j = 0; j < targets_.size(); ++j) {
      if (!std::isfinite(dist_[j])) {
        // No forward route, but the same edge a little behind: the fix of a standing car (or
        // one that pulls away) jittered back. Linked as a backtrack on the edge, whatever
        // other candidate links this one forward (else the car would have to come round
        // again, or Viterbi take the detour another candidate offers).
        const double back_m = prev[i].proj.offset_m - cur[j].proj.offset_m;
        if (jitter_m > 0.0 && cur[j].proj.edge == prev[i].proj.edge && back_m <= jitter_m) {
          accumulate(prev[i], static_cast<int>(i), cur[j],
                     transitionLogLikelihood(back_m, prev[i].proj, cur[j].proj, motion) -
                         cfg_.transition.backtrack_penalty_per_m * back_m - extra_cost);
          any = true;
        }
        continue;
      }
      const double t =
          transitionLogLikelihood(dist_[j], prev[i].proj, cur[j].proj, motion) +
          implausibleSpeedLogLikelihood(dist_[j], net_.edge(prev[i].proj.edge).road_class,
                                        net_.edge(cur[j].proj.edge).road_class, motion.gap_s,
                                        cfg_.transition.plausible_speed_slack_m, motion.beta_m);
      accumulate(prev[i], static_cast<int>(i), cur[j], t - extra_cost);
      any = true;
    }
  }
  return any;
}

bool HmmStepper::backtrackPass(const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                               const Motion& motion, double tolerance_m, bool every_candidate) {
  Motion back = motion;
  back.turn_rad = kUnknown;  // a jitter backwards says nothing of the turn
  bool any = false;
  for (Candidate& c : cur) {
    if (c.offroad || (c.score != kNegInf && !every_candidate)) continue;
    for (std::size_t i = 0; i < prev.size(); ++i) {
      if (prev[i].score == kNegInf || prev[i].offroad ||
          !router_.route({c.proj.edge, c.proj.offset_m}, {prev[i].proj.edge, prev[i].proj.offset_m},
                         {tolerance_m, false}, route_)) {
        continue;
      }
      const double t = transitionLogLikelihood(route_.distance_m, prev[i].proj, c.proj, back);
      accumulate(prev[i], static_cast<int>(i), c,
                 t - cfg_.transition.backtrack_penalty_per_m * route_.distance_m);
      any = true;
    }
  }
  return any;
}

Motion HmmStepper::motionBetween(const Observation& a, const Observation& b, double moved_m,
                                 bool odometer, double turn_rad) const {
  Motion motion;
  const bool timed = std::isfinite(a.time_s) && std::isfinite(b.time_s) && b.time_s > a.time_s;
  motion.gap_s = timed ? b.time_s - a.time_s : kUnknown;
  motion.moved_m = moved_m;
  // The transition's scale, time-scaled: beta + beta_per_s x (gap - 1 s).
  const double beyond_s = timed ? std::max(0.0, motion.gap_s - 1.0) : 0.0;
  motion.beta_m =
      odometer ? cfg_.transition.odometer_beta_m + cfg_.transition.odometer_beta_per_s * beyond_s
               : cfg_.transition.beta_m + cfg_.transition.beta_per_s * beyond_s;
  motion.turn_rad = turn_rad;
  motion.turn_scale_rad = degToRad(cfg_.transition.turn_scale_deg);
  return motion;
}

Link HmmStepper::roadLinks(const Observation& a, const Observation& b, bool odometer,
                           const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                           const Motion& motion) {
  const double bound = routeBoundM(a, b, motion.moved_m, odometer);
  budgeted_ = cfg_.transition.max_settled_per_s > 0.0;
  const double budget_s = std::isfinite(motion.gap_s) ? std::max(motion.gap_s, 1.0) : 1.0;
  budget_left_ =
      budgeted_ ? static_cast<std::size_t>(cfg_.transition.max_settled_per_s * budget_s) : 0;
  over_budget_ = false;
  targets_.clear();
  for (const Candidate& c : cur) {
    if (!c.offroad) targets_.push_back({c.proj.edge, c.proj.offset_m});
  }
  dist_.assign(targets_.size(), 0.0);
  // Standstill jitter: a fix a few metres behind the last one has no forward route short
  // enough. Link it backwards rather than break, loop round the block, or take the jitter for
  // a drive the other way: on the same edge in the forward pass when the car stood, and every
  // candidate that got no forward link gets a backward one. On a two-way road a forward route
  // always exists (the U-turn at a dead end, or round a block), so when the car stood (its odometer
  // moved less than standing_odometer_m; without one, the fix moved less than its error) every
  // candidate gets the backward link too and Viterbi weighs it against those routes.
  const double tolerance_m = std::max(cfg_.transition.backtrack_tolerance_m, 2.0 * b.sigma_m);
  const bool standing = odometer ? motion.moved_m < cfg_.transition.standing_odometer_m
                                 : motion.moved_m <= tolerance_m;
  // Same-edge jitter is linked in the forward pass where the car stood at either epoch (its
  // receiver's speed says so) or moved too little to tell.
  const auto stands = [&](const Observation& o) {
    return std::isfinite(o.speed_mps) && o.speed_mps < cfg_.stop.max_speed_mps;
  };
  const bool stood = standing || stands(a) || stands(b);
  const bool forward =
      forwardPass(prev, cur, motion, {bound, false}, 0.0, stood ? tolerance_m : 0.0);
  const bool backward = backtrackPass(prev, cur, motion, tolerance_m, standing);
  if (forward) return Link::kForward;
  if (backward) return Link::kBacktrack;
  // A U-turn at an intersection, penalised, before giving up on the piece.
  return forwardPass(prev, cur, motion, {bound, true}, cfg_.transition.uturn_penalty, 0.0)
             ? Link::kUTurn
             : Link::kNone;
}

bool HmmStepper::implausibleJump(const Observation& a, const Observation& b) const {
  const double limit_mps = cfg_.transition.max_jump_speed_mps;
  const double gap_s = b.time_s - a.time_s;
  if (!(limit_mps > 0.0) || !(gap_s > 0.0)) return false;  // untimed, or a clock gone back
  const double straight =
      std::hypot(b.position.east_m - a.position.east_m, b.position.north_m - a.position.north_m);
  return straight - 3.0 * std::hypot(a.sigma_m, b.sigma_m) > limit_mps * gap_s;
}

Link HmmStepper::link(const Observation& a, const Observation& b, double moved_m, bool odometer,
                      double turn_rad, const std::vector<Candidate>& prev,
                      std::vector<Candidate>& cur) {
  for (Candidate& c : cur) {
    c.score = kNegInf;
    c.forward = kNegInf;
    c.back = -1;
  }
  // A jump the car cannot drive in the time given (OSRM's speed threshold) links nothing: the
  // piece ends, and the next starts on the road under the later fix.
  if (implausibleJump(a, b)) return Link::kNone;
  const Motion motion = motionBetween(a, b, moved_m, odometer, turn_rad);
  const Link road = roadLinks(a, b, odometer, prev, cur, motion);
  // The off-road state goes on beside the road links; where no road links, it carries the
  // piece only for a car that was off the road already (else the piece breaks, as before:
  // nothing in `cur` was linked).
  const bool was_off = !prev.empty() && prev.back().offroad && prev.back().score == 0.0;
  if (road == Link::kNone && !was_off) return Link::kNone;
  const bool off = offroadPass(a, b, prev, cur, motion);
  if (road != Link::kNone) return road;
  return off ? Link::kOffRoad : Link::kNone;
}

bool HmmStepper::offroadPass(const Observation& a, const Observation& b,
                             const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                             const Motion& motion) {
  const double gap_s = std::isfinite(motion.gap_s) ? motion.gap_s : 1.0;  // untimed: 1 s
  // Across a long gap the straight line says too little: no off-road link at all there (it
  // would skip the route's length between the epochs).
  if (cfg_.off_road.sigmas <= 0.0 || gap_s > cfg_.off_road.max_gap_s) return false;
  // Off the road the car's path is unknown: only a straight line longer than the distance it
  // moved (beyond the fixes' errors) counts against a link.
  const double tolerance_m = 2.0 * std::hypot(a.sigma_m, b.sigma_m);
  const auto link_cost = [&](const EastNorth& from, const EastNorth& to) {
    const double straight = std::hypot(to.east_m - from.east_m, to.north_m - from.north_m);
    return -std::max(0.0, straight - motion.moved_m - tolerance_m) / motion.beta_m;
  };
  bool any = false;
  for (std::size_t i = 0; i < prev.size(); ++i) {
    if (prev[i].score == kNegInf) continue;
    const EastNorth& from = prev[i].offroad ? a.position : prev[i].proj.snapped;
    for (Candidate& c : cur) {
      if (prev[i].offroad == c.offroad && !c.offroad) continue;  // road to road: done above
      const EastNorth& to = c.offroad ? b.position : c.proj.snapped;
      // Time off the road costs offroad_per_s: all of the gap between two off-road epochs,
      // half of it on the way off or back.
      const bool stay = prev[i].offroad == c.offroad;
      const double off_s = stay ? gap_s : 0.5 * gap_s;
      const double cost = cfg_.off_road.per_s * off_s + (stay ? 0.0 : cfg_.off_road.switch_penalty);
      accumulate(prev[i], static_cast<int>(i), c, link_cost(from, to) - cost);
      any = true;
    }
  }
  return any;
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

namespace nav::mapmatch {

double emissionLogLikelihood(const Observation& o, const maps::EdgeProjection& p, bool tunnel,
                             const MatchConfig& cfg, int lanes) {
  double e = 0.0;
  if (lanes <= 1 || cfg.emission.lane_width_m <= 0.0) {
    const double z = p.distance_m / o.sigma_m;
    e = -0.5 * z * z;
  } else {
    // log of (1/n) sum_k N(cross - c_k; sigma), c_k the lane centres, relative to the peak.
    const int n = std::min(lanes, maps::kMaxLanes);
    const double cross = p.distance_m;  // the mixture is symmetric: the side does not matter
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double z = (cross - (k - 0.5 * (n - 1)) * cfg.emission.lane_width_m) / o.sigma_m;
      sum += std::exp(-0.5 * z * z);
    }
    e = std::log(std::max(sum / n, 1e-300));
  }
  if (o.gps && tunnel) e -= cfg.emission.tunnel_penalty;
  if (std::isfinite(o.heading_rad)) {
    const double sd =
        std::isfinite(o.heading_sd_rad) ? o.heading_sd_rad : degToRad(cfg.emission.heading_sd_deg);
    const double dh = wrapPi(o.heading_rad - p.bearing_rad) / sd;
    e += -0.5 * dh * dh;
  }
  return e;
}

double plausibleSpeedMps(maps::RoadClass c) {
  using maps::RoadClass;
  switch (c) {
    case RoadClass::kMotorway:
    case RoadClass::kMotorwayLink:
      return 45.0;
    case RoadClass::kTrunk:
    case RoadClass::kTrunkLink:
      return 38.0;
    case RoadClass::kPrimary:
    case RoadClass::kPrimaryLink:
      return 33.0;
    case RoadClass::kSecondary:
    case RoadClass::kSecondaryLink:
      return 30.0;
    case RoadClass::kTertiary:
    case RoadClass::kTertiaryLink:
      return 27.0;
    case RoadClass::kUnclassified:
    case RoadClass::kResidential:
      return 22.0;
    case RoadClass::kLivingStreet:
    case RoadClass::kService:
      return 15.0;
    case RoadClass::kCount:
      break;
  }
  return 45.0;
}

double implausibleSpeedLogLikelihood(double route_m, maps::RoadClass a, maps::RoadClass b,
                                     double gap_s, double slack_m, double beta_m) {
  if (!std::isfinite(gap_s) || gap_s <= 0.0) return 0.0;
  const double plausible_m = std::max(plausibleSpeedMps(a), plausibleSpeedMps(b)) * gap_s + slack_m;
  return -std::max(0.0, route_m - plausible_m) / beta_m;
}

double offroadEmissionLogLikelihood(const Observation& o, const MatchConfig& cfg) {
  const double z =
      std::max(cfg.off_road.sigmas * o.sigma_m, cfg.off_road.min_distance_m) / o.sigma_m;
  return -0.5 * z * z;
}

double transitionLogLikelihood(double route_m, const maps::EdgeProjection& a,
                               const maps::EdgeProjection& b, const Motion& motion) {
  double t = -std::abs(route_m - motion.moved_m) / motion.beta_m;
  if (std::isfinite(motion.turn_rad)) {
    const double road_turn = wrapPi(b.bearing_rad - a.bearing_rad);
    t += -std::abs(wrapPi(road_turn - motion.turn_rad)) / motion.turn_scale_rad;
  }
  return t;
}

}  // namespace nav::mapmatch
