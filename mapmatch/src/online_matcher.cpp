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
    for (Slot& s : ring) s.cand.reserve(cfg.max_candidates);
    scratch.reserve(cfg.max_candidates);
  }
  const maps::RoadNetwork& net;
  MatchConfig cfg;
  std::size_t lag;
  HmmStepper hmm;
  std::vector<Slot> ring;  ///< the last lag + 2 epochs that had candidates (lag back + prev)
  std::size_t head = 0;    ///< slot of the newest
  std::size_t filled = 0;
  std::vector<Candidate> scratch;
  double odo_since = 0.0, turn_since = 0.0;
  bool odo_ok = true;
  double travelled = 0.0;  ///< odometer total since the start (NaN once a step was unknown)
  std::size_t breaks = 0;
  OnlineMatch current, delayed;

  void fill(OnlineMatch& m, const Slot& s, std::size_t i) const {
    const Candidate& c = s.cand[i];
    m.matched = true;
    m.time_s = s.obs.time_s;
    m.edge = c.proj.edge;
    m.way_id = net.edge(c.proj.edge).way_id;
    m.offset_m = c.proj.offset_m;
    m.snapped = c.proj.snapped;
    m.bearing_rad = c.proj.bearing_rad;
    m.candidates = s.cand.size();
    m.travelled_m = s.travelled_m;
    double second = 0.0;
    m.confidence = std::exp(c.forward);
    for (std::size_t k = 0; k < s.cand.size(); ++k) {
      if (k != i) second = std::max(second, std::exp(s.cand[k].forward));
    }
    m.ambiguous = m.confidence < 0.7 || second > 0.5 * m.confidence;
  }
};

}  // namespace detail

OnlineMatcher::OnlineMatcher(const maps::RoadNetwork& net, const MatchConfig& cfg, std::size_t lag)
    : s_(std::make_unique<detail::OnlineState>(net, cfg, lag)) {}
OnlineMatcher::~OnlineMatcher() = default;

void OnlineMatcher::reset() {
  s_->filled = 0;
  s_->odo_since = s_->turn_since = 0.0;
  s_->odo_ok = true;
  s_->travelled = 0.0;
  s_->current = {};
  s_->delayed = {};
}

std::size_t OnlineMatcher::breaks() const { return s_->breaks; }
const OnlineMatch& OnlineMatcher::lagged() const { return s_->delayed; }

const OnlineMatch& OnlineMatcher::push(const Observation& o) {
  detail::OnlineState& s = *s_;
  if (std::isfinite(o.distance_since_prev_m)) {
    s.odo_since += o.distance_since_prev_m;
    s.travelled += o.distance_since_prev_m;
  } else {
    s.odo_ok = false;
    // The very first epoch has no previous one; any later gap makes the total unknown.
    if (s.filled > 0 || s.current.matched) s.travelled = kUnknown;
  }
  s.turn_since += o.turn_since_prev_rad;
  s.hmm.findCandidates(o, s.scratch);
  s.current = {};
  s.current.time_s = o.time_s;
  if (s.scratch.empty()) return s.current;  // far from every road: not forced onto one

  const std::size_t next = s.filled == 0 ? 0 : (s.head + 1) % s.ring.size();
  detail::Slot& slot = s.ring[next];
  slot.obs = o;
  slot.travelled_m = s.travelled;
  slot.cand.swap(s.scratch);  // both keep their capacity: no allocation
  detail::Link link = detail::Link::kNone;
  if (s.filled > 0) {
    const detail::Slot& prev = s.ring[s.head];
    double moved = std::hypot(o.position.east_m - prev.obs.position.east_m,
                              o.position.north_m - prev.obs.position.north_m);
    if (s.odo_ok) moved = s.odo_since;
    link = s.hmm.link(prev.obs, o, moved, s.odo_ok, s.turn_since, prev.cand, slot.cand);
  }
  if (link == detail::Link::kNone) {
    if (s.filled > 0) ++s.breaks;
    detail::HmmStepper::start(slot.cand);
    s.filled = 0;
  } else {
    detail::HmmStepper::normalise(slot.cand);
  }
  s.head = next;
  s.filled = std::min(s.filled + 1, s.ring.size());
  s.odo_since = s.turn_since = 0.0;
  s.odo_ok = true;

  std::size_t best = 0;
  for (std::size_t i = 1; i < slot.cand.size(); ++i) {
    if (slot.cand[i].score > slot.cand[best].score) best = i;
  }
  s.fill(s.current, slot, best);
  // Fixed lag: follow the back-pointers `lag` epochs back from the best candidate now.
  s.delayed = {};
  if (s.lag == 0) {
    s.delayed = s.current;
  } else if (s.filled > s.lag) {
    std::size_t at = s.head, idx = best;
    for (std::size_t k = 0; k < s.lag; ++k) {
      const int back = s.ring[at].cand[idx].back;
      if (back < 0) break;
      at = (at + s.ring.size() - 1) % s.ring.size();
      idx = static_cast<std::size_t>(back);
      if (k + 1 == s.lag) s.fill(s.delayed, s.ring[at], idx);
    }
  }
  return s.current;
}

}  // namespace nav::mapmatch
