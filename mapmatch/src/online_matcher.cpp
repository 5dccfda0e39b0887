#include "nav/mapmatch/online_matcher.hpp"

#include <cmath>

#include "hmm.hpp"

namespace nav::mapmatch {
namespace detail {

struct Slot {
  Observation obs;
  double travelled_m = kUnknown;
  std::vector<Candidate> cand;
};

class OnlineState {
 public:
  OnlineState(const maps::RoadNetwork& n, const MatchConfig& c, std::size_t l)
      : net(n), cfg(c), lag(l), hmm(n, cfg), ring(l + 2) {
    for (Slot& s : ring) s.cand.reserve(hmm.maxCandidates());
    scratch.reserve(hmm.maxCandidates());
  }
  const maps::RoadNetwork& net;
  MatchConfig cfg;
  std::size_t lag;
  HmmStepper hmm;
  std::vector<Slot> ring;  ///< the last lag + 2 epochs that had candidates (lag back + prev)
  std::vector<Candidate> scratch;
  std::size_t breaks = 0;
  std::size_t over_budget = 0;
  /// Everything reset() forgets (the ring's candidates keep their capacity): assigned {}.
  struct Progress {
    std::size_t head = 0;  ///< slot of the newest
    std::size_t filled = 0;
    double odo_since = 0.0, turn_since = 0.0;
    bool odo_ok = true;
    double travelled = 0.0;  ///< odometer total since the start (NaN once a step was unknown)
    OnlineMatch current, delayed;
  } p;

  /// Sums the car's own motion since the last epoch with candidates.
  void noteMotion(const Observation& o) {
    if (std::isfinite(o.distance_since_prev_m)) {
      p.odo_since += o.distance_since_prev_m;
      p.travelled += o.distance_since_prev_m;
    } else {
      p.odo_ok = false;
      // The very first epoch has no previous one; any later gap makes the total unknown.
      if (p.filled > 0 || p.current.matched) p.travelled = kUnknown;
    }
    p.turn_since += o.turn_since_prev_rad;
  }

  /// Links the new slot to the newest one, or starts a new piece there.
  void link(Slot& slot) {
    Link l = Link::kNone;
    if (p.filled > 0) {
      const Slot& prev = ring[p.head];
      double moved = std::hypot(slot.obs.position.east_m - prev.obs.position.east_m,
                                slot.obs.position.north_m - prev.obs.position.north_m);
      if (p.odo_ok) moved = p.odo_since;
      l = hmm.link(prev.obs, slot.obs, moved, p.odo_ok, p.turn_since, prev.cand, slot.cand);
      if (hmm.lastLinkOverBudget()) ++over_budget;
    }
    if (l == Link::kNone) {
      if (p.filled > 0) ++breaks;
      HmmStepper::start(slot.cand);
      p.filled = 0;
    } else {
      HmmStepper::normalise(slot.cand);
    }
  }

  /// Fixed lag: the back-pointers followed `lag` epochs back from candidate `best` now.
  void followLag(std::size_t best) {
    p.delayed = {};
    if (lag == 0) {
      p.delayed = p.current;
      return;
    }
    if (p.filled <= lag) return;
    std::size_t at = p.head, idx = best;
    for (std::size_t k = 0; k < lag; ++k) {
      const int back = ring[at].cand[idx].back;
      if (back < 0) return;
      at = (at + ring.size() - 1) % ring.size();
      idx = static_cast<std::size_t>(back);
    }
    fill(p.delayed, ring[at], idx);
  }

  void fill(OnlineMatch& m, const Slot& s, std::size_t i) const {
    const Candidate& c = s.cand[i];
    m.time_s = s.obs.time_s;
    m.candidates = s.cand.size();
    m.travelled_m = s.travelled_m;
    m.confidence = std::exp(c.forward);
    if (c.offroad) {  // off the road: no edge, the engine takes no road measurement
      m.offroad = true;
      m.snapped = s.obs.position;
      return;
    }
    m.matched = true;
    m.edge = c.proj.edge;
    m.way_id = net.edge(c.proj.edge).way_id;
    m.offset_m = c.proj.offset_m;
    m.snapped = c.proj.snapped;
    m.bearing_rad = c.proj.bearing_rad;
    double second = 0.0;
    for (std::size_t k = 0; k < s.cand.size(); ++k) {
      if (k != i) second = std::max(second, std::exp(s.cand[k].forward));
    }
    m.ambiguous = m.confidence < cfg.ambiguity.below_confidence ||
                  second > cfg.ambiguity.second_ratio * m.confidence;
  }
};

}  // namespace detail

OnlineMatcher::OnlineMatcher(const maps::RoadNetwork& net, const MatchConfig& cfg, std::size_t lag)
    : s_(std::make_unique<detail::OnlineState>(net, cfg, lag)) {}
OnlineMatcher::~OnlineMatcher() = default;

void OnlineMatcher::reset() { s_->p = {}; }

std::size_t OnlineMatcher::breaks() const { return s_->breaks; }
std::size_t OnlineMatcher::overBudget() const { return s_->over_budget; }
const OnlineMatch& OnlineMatcher::lagged() const { return s_->p.delayed; }

const OnlineMatch& OnlineMatcher::push(const Observation& o) {
  detail::OnlineState& s = *s_;
  s.noteMotion(o);
  s.hmm.findCandidates(o, s.p.filled > 0 ? o.time_s - s.ring[s.p.head].obs.time_s : kUnknown,
                       s.scratch);
  s.p.current = {};
  s.p.current.time_s = o.time_s;
  if (s.scratch.empty()) return s.p.current;  // far from every road: not forced onto one
  const std::size_t next = s.p.filled == 0 ? 0 : (s.p.head + 1) % s.ring.size();
  detail::Slot& slot = s.ring[next];
  slot.obs = o;
  slot.travelled_m = s.p.travelled;
  slot.cand.swap(s.scratch);  // both keep their capacity: no allocation
  s.link(slot);
  s.p.head = next;
  s.p.filled = std::min(s.p.filled + 1, s.ring.size());
  s.p.odo_since = s.p.turn_since = 0.0;
  s.p.odo_ok = true;
  std::size_t best = 0;
  for (std::size_t i = 1; i < slot.cand.size(); ++i) {
    if (slot.cand[i].score > slot.cand[best].score) best = i;
  }
  s.fill(s.p.current, slot, best);
  s.followLag(best);
  return s.p.current;
}

}  // namespace nav::mapmatch
