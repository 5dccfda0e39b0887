#pragma once
// The HMM step shared by the offline (matchTrace) and online (OnlineMatcher) decoders: candidate
// search with emissions, and linking one epoch's candidates to the previous one's with
// transitions. Private to nav::mapmatch.
#include <limits>
#include <vector>

#include "nav/mapmatch/hmm_model.hpp"
#include "nav/mapmatch/matcher.hpp"
#include "nav/maps/router.hpp"

namespace nav::mapmatch::detail {

inline constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Candidate {
  maps::EdgeProjection proj;
  double emission = 0.0;     ///< log
  double score = kNegInf;    ///< Viterbi log score
  double forward = kNegInf;  ///< forward log probability (for the posterior)
  int back = -1;
  bool offroad = false;  ///< the off-road state (no edge): always the last candidate of an epoch
};

double logSumExp(double a, double b);

/// How two epochs were linked.
enum class Link { kNone, kForward, kBacktrack, kUTurn, kOffRoad };

class HmmStepper {
 public:
  HmmStepper(const maps::RoadNetwork& net, const MatchConfig& cfg);

  /// Candidates of `o` with their emissions, best first, at most cfg.candidates.max_candidates
  /// roads (more at long gaps: `gap_s`, the time since the previous epoch), then the off-road state
  /// when MatchConfig::off_road.sigmas > 0 (the only candidate of a fix far from every road).
  /// Allocation-free once the buffers have grown to the largest candidate set seen.
  void findCandidates(const Observation& o, double gap_s, std::vector<Candidate>& out);
  /// The most candidates findCandidates() returns (for reserving).
  std::size_t maxCandidates() const;

  /// Links `cur` to `prev` (scores and forward probabilities of `cur` set, back-pointers into
  /// `prev`). `moved_m`: distance the car moved (odometer or straight line), `odometer`: whether
  /// it came from the odometer; `turn_rad`: the car's heading change (NaN if unknown).
  Link link(const Observation& a, const Observation& b, double moved_m, bool odometer,
            double turn_rad, const std::vector<Candidate>& prev, std::vector<Candidate>& cur);

  /// Epochs `a` to `b` need a faster speed than TransitionConfig::max_jump_speed_mps along
  /// their straight line, beyond three sigma of the fixes: no car drove it.
  bool implausibleJump(const Observation& a, const Observation& b) const;

  /// Starts a new piece at `cur`: scores from emissions alone.
  static void start(std::vector<Candidate>& cur);
  /// Subtracts the best score and normalises the forward probabilities.
  static void normalise(std::vector<Candidate>& cur);

  maps::Router& router() { return router_; }
  /// Whether the last link() ran out of its work budget
  /// (MatchConfig::transition.max_settled_per_s).
  bool lastLinkOverBudget() const { return over_budget_; }

 private:
  /// Adds the path through `p` (index `i`) with log transition `transition` to `c`'s Viterbi
  /// score and forward probability.
  static void accumulate(const Candidate& p, int i, Candidate& c, double transition);
  /// What the car did between epochs `a` and `b`, with the transition's scales.
  Motion motionBetween(const Observation& a, const Observation& b, double moved_m, bool odometer,
                       double turn_rad) const;
  /// Links `cur` to `prev` on the road: forward routes, standstill jitter backwards, else a
  /// penalised U-turn at an intersection; kNone when nothing links.
  Link roadLinks(const Observation& a, const Observation& b, bool odometer,
                 const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                 const Motion& motion);
  /// How far a route between the two epochs may be searched.
  double routeBoundM(const Observation& a, const Observation& b, double moved_m,
                     bool odometer) const;
  /// Links every candidate of `cur` reachable forward from `prev`, and those on the same edge
  /// up to `jitter_m` behind (0: none) as backtracks; false if none is.
  bool forwardPass(const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                   const Motion& motion, const maps::RouteOptions& options, double extra_cost,
                   double jitter_m);
  /// Links the off-road state: entering it from a road candidate, staying in it, leaving it
  /// for a road candidate (each at the straight-line distance against the distance moved);
  /// none across a gap longer than MatchConfig::off_road.max_gap_s.
  bool offroadPass(const Observation& a, const Observation& b, const std::vector<Candidate>& prev,
                   std::vector<Candidate>& cur, const Motion& motion);
  /// Links the unlinked candidates of `cur` (every candidate with `every_candidate`: a car
  /// that stands) backwards to `prev` within `tolerance_m`.
  bool backtrackPass(const std::vector<Candidate>& prev, std::vector<Candidate>& cur,
                     const Motion& motion, double tolerance_m, bool every_candidate);
  const maps::RoadNetwork& net_;
  const MatchConfig& cfg_;
  maps::Router router_;
  std::vector<maps::EdgeProjection> found_;
  std::vector<maps::EdgePosition> targets_;
  std::vector<double> dist_;
  maps::RouteResult route_;
  std::size_t budget_left_ = 0;  ///< router edges the current link() may still settle
  bool budgeted_ = false;
  bool over_budget_ = false;
};

}  // namespace nav::mapmatch::detail
