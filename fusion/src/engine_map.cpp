// The engine's map side: a matcher epoch once a second and the feedback aids' proposals.
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::fusion {

void Engine::feedMap(double time_s) {
  if (!map_aid_ || !filter_.headingKnown() || !filter_.positionKnown()) return;
  const NavVector& x = filter_.state();
  const Propagation& p = filter_.lastPropagation();
  map_aid_->addMotion(std::abs(travel_.last_step_m), p.turn_rad, x(kTheta), {x(kEast), x(kNorth)});
  const auto epoch =
      map_aid_->step(time_s, distance_.speedMps() * x(kOdoScale), distance_.reverse(), filter_,
                     compass_.lastFusedS(), compass_.calibrated());
  if (epoch) applyMapEpoch(*epoch);
}

template <int M>
Engine::Applied Engine::applyMap(AidStatus& status, double time_s, const AidDecision<M>& d,
                                 const Applied* verdict) {
  const Eigen::Vector2d before(filter_.state()(kEast), filter_.state()(kNorth));
  const Applied a = apply(status, time_s, d, verdict);
  const Eigen::Vector2d after(filter_.state()(kEast), filter_.state()(kNorth));
  const bool updated = d.action == AidAction::kFuse || d.action == AidAction::kWiden;
  if (updated && a.result.fused()) map_aid_->noteCorrection(after - before);
  return a;
}

void Engine::applyMapEpoch(const MapEpoch& epoch) {
  MapAid& aid = *map_aid_;
  const double t = epoch.time_s;
  RoadHeadingAid& road = aid.roadHeading();
  const AidDecision<1> heading = road.propose(epoch, filter_);
  if (heading.action == AidAction::kFuse) {
    const Applied a = applyMap(road.status(), t, heading);
    // Overconfident: the heading widened by the disagreement and the road offered again.
    const AidDecision<1> widen = road.afterUpdate(a.result, epoch, filter_);
    if (widen.action == AidAction::kWiden) {
      road.afterUpdate(applyMap(road.status(), t, widen).result, epoch, filter_);
    }
  } else {
    applyMap(aid.curveHeading().status(), t, aid.curveHeading().propose(epoch, filter_));
  }
  if (!epoch.gps_quiet) return;
  JunctionTurnAid& turn = aid.junctionTurn();
  const Applied at_turn = applyMap(turn.status(), t, turn.propose(epoch, filter_));
  turn.afterUpdate(at_turn.result);
  const Applied across =
      applyMap(aid.acrossRoad().status(), t, aid.acrossRoad().propose(epoch, filter_));
  if (at_turn.result.fused() || across.result.fused()) {
    source_ = PositionSource::kMap;
    corrected_at_s_ = t;
  }
}

const mapmatch::OnlineMatch& Engine::lastMatch() const {
  static const mapmatch::OnlineMatch kNone;
  return map_aid_ ? map_aid_->lastMatch() : kNone;
}

const mapmatch::OnlineMatch& Engine::laggedMatch() const {
  static const mapmatch::OnlineMatch kNone;
  return map_aid_ ? map_aid_->lastLagged() : kNone;
}

}  // namespace nav::fusion
