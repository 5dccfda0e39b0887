// The engine's map side: a matcher epoch once a second and the feedback aids' proposals.
#include <cmath>

#include "nav/core/angles.hpp"
#include "nav/fusion/engine.hpp"

namespace nav::fusion {

void Engine::feedMap(double time_s) {
  if (!map_aid_ || !filter_.headingKnown() || !filter_.positionKnown()) return;
  const NavVector& x = filter_.state();
  const Propagation& p = filter_.lastPropagation();
  map_aid_->addMotion(std::abs(last_step_distance_m_), p.turn_rad, x(kTheta),
                      {x(kEast), x(kNorth)});
  const auto epoch = map_aid_->step(time_s, speed_mps_ * x(kOdoScale), reverse_, filter_,
                                    compass_.lastFusedS(), compass_.calibrated());
  if (epoch) applyMapEpoch(*epoch);
}

template <int M>
UpdateResult Engine::applyMapProposal(const Proposal<M>& p) {
  const Eigen::Vector2d before(filter_.state()(kEast), filter_.state()(kNorth));
  const UpdateResult r = applyProposal(p);
  const Eigen::Vector2d after(filter_.state()(kEast), filter_.state()(kNorth));
  if (r.fused()) map_aid_->noteCorrection(after - before);
  return r;
}

void Engine::applyMapEpoch(const MapEpoch& epoch) {
  MapAid& aid = *map_aid_;
  if (auto p = aid.roadHeading().propose(epoch, filter_)) {
    const UpdateResult r = applyMapProposal(*p);
    if (auto widen = aid.roadHeading().record(r, epoch, filter_)) {
      // Overconfident: widen the heading by the disagreement and offer the road again.
      filter_.widen(kTheta, *widen);
      if (auto again = aid.roadHeading().propose(epoch, filter_)) {
        aid.roadHeading().record(applyMapProposal(*again), epoch, filter_);
      }
    }
  } else if (auto c = aid.curveHeading().propose(epoch, filter_)) {
    const UpdateResult rr = applyMapProposal(*c);
    aid.curveHeading().record(rr);
  }
  if (!epoch.gps_quiet) return;
  bool moved = false;
  if (auto t = aid.junctionTurn().propose(epoch, filter_)) {
    const UpdateResult r = applyMapProposal(*t);
    aid.junctionTurn().record(r);
    moved = r.fused();
  }
  if (auto a = aid.acrossRoad().propose(epoch, filter_)) {
    const UpdateResult r = applyMapProposal(*a);
    aid.acrossRoad().record(r);
    moved = moved || r.fused();
  }
  if (moved) source_ = PositionSource::kMap;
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
