#include "nav/sim/road_drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nav/core/angles.hpp"
#include "nav/maps/road_class.hpp"

namespace nav::sim {
namespace {

double classSpeed(maps::RoadClass c) {
  using maps::RoadClass;
  switch (c) {
    case RoadClass::kMotorway:
      return 30.0;
    case RoadClass::kTrunk:
      return 25.0;
    case RoadClass::kPrimary:
      return 16.0;
    case RoadClass::kSecondary:
      return 14.0;
    case RoadClass::kTertiary:
      return 12.5;
    case RoadClass::kMotorwayLink:
    case RoadClass::kTrunkLink:
      return 15.0;
    case RoadClass::kPrimaryLink:
    case RoadClass::kSecondaryLink:
    case RoadClass::kTertiaryLink:
      return 11.0;
    case RoadClass::kLivingStreet:
      return 5.0;
    case RoadClass::kService:
      return 6.0;
    default:
      return 11.0;
  }
}

bool isLink(maps::RoadClass c) {
  return c >= maps::RoadClass::kMotorwayLink && c <= maps::RoadClass::kTertiaryLink;
}

double classWeight(maps::RoadClass c, bool highways, bool links) {
  const double v = classSpeed(c);
  if (links && isLink(c)) return 1e6;  // whenever a ramp leaves, take it
  return highways || links ? v * v * v : v;
}

}  // namespace

/// The edges a car on `e` may take next: the allowed turns at its end, or the turn round at a
/// dead end.
template <class F>
void forEachNext(const maps::RoadNetwork& net, EdgeIndex e, F&& f) {
  bool any = false;
  for (EdgeIndex n : net.outEdges(net.edge(e).to)) {
    const bool uturn = net.edge(e).has_reverse && net.edge(e).reverse == n;
    if (uturn || !net.turnAllowed(e, n)) continue;
    any = true;
    f(n);
  }
  if (!any && net.edge(e).has_reverse) f(net.edge(e).reverse);
}

std::vector<bool> mainComponent(const maps::RoadNetwork& net) {
  // Tarjan's algorithm, iterative (a country's roads would overflow a recursive one).
  const std::size_t n = net.edgeCount();
  constexpr std::uint32_t kUnseen = UINT32_MAX;
  std::vector<std::uint32_t> index(n, kUnseen), low(n, 0), comp(n, kUnseen);
  std::vector<bool> on_stack(n, false);
  std::vector<std::uint32_t> stack;
  std::vector<std::pair<std::uint32_t, std::vector<std::uint32_t>>> frames;
  std::uint32_t next_index = 0, comps = 0;
  std::vector<std::size_t> comp_size;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kUnseen) continue;
    const auto open = [&](std::uint32_t v) {
      index[v] = low[v] = next_index++;
      stack.push_back(v);
      on_stack[v] = true;
      std::vector<std::uint32_t> succ;
      forEachNext(net, EdgeIndex(v), [&](EdgeIndex w) { succ.push_back(w.value()); });
      frames.emplace_back(v, std::move(succ));
    };
    open(root);
    while (!frames.empty()) {
      auto& [v, succ] = frames.back();
      if (!succ.empty()) {
        const std::uint32_t w = succ.back();
        succ.pop_back();
        if (index[w] == kUnseen) {
          open(w);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const std::uint32_t done = v;
      frames.pop_back();
      if (!frames.empty()) low[frames.back().first] = std::min(low[frames.back().first], low[done]);
      if (low[done] != index[done]) continue;
      comp_size.push_back(0);
      for (std::uint32_t w = kUnseen; w != done;) {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        comp[w] = comps;
        ++comp_size.back();
      }
      ++comps;
    }
  }
  const auto biggest = static_cast<std::uint32_t>(
      std::max_element(comp_size.begin(), comp_size.end()) - comp_size.begin());
  std::vector<bool> main(n, false);
  for (std::size_t e = 0; e < n; ++e) main[e] = comp[e] == biggest;
  return main;
}

RoadDrive::RoadDrive(const maps::RoadNetwork& net, const RoadDriveConfig& cfg, std::uint64_t seed)
    : net_(net), cfg_(cfg), rng_(seed), in_main_(mainComponent(net)) {
  for (double& p : err_phase_) p = std::uniform_real_distribution<double>(0.0, 2.0 * kPi)(rng_);
  if (net.edgeCount() == 0) throw std::invalid_argument("RoadDrive: the map has no roads");
  // Start on a longish edge of a real road, in the open: a car is not parked in a tunnel.
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(net.edgeCount() - 1));
  EdgeIndex start = EdgeIndex(pick(rng_));
  for (int tries = 0; tries < 1000; ++tries) {
    const EdgeIndex e(pick(rng_));
    if (in_main_[e.value()] && net.edge(e).length_m > 100.0 && !net.edge(e).tunnel &&
        net.outEdges(net.edge(e).to).size() >= 2) {
      start = e;
      break;
    }
  }
  route_.push_back(start);
  start_offset_m_ = offset_m_ = 0.25 * net.edge(start).length_m;
  const EastNorth p = lanePoint(start, offset_m_);
  s_.east_m = p.east_m;
  s_.north_m = p.north_m;
  const EastNorth q = lanePoint(start, offset_m_ + 5.0);
  s_.heading_deg = wrap360Deg(radToDeg(std::atan2(q.east_m - p.east_m, q.north_m - p.north_m)));
}

double RoadDrive::speedLimit(EdgeIndex e) const { return classSpeed(net_.edge(e).road_class); }

EastNorth RoadDrive::lanePoint(EdgeIndex e, double offset) const {
  const maps::EdgeProjection p = maps::pointAlongEdge(net_, e, offset);
  const bool two_way = net_.edge(e).has_reverse;
  const double lane = two_way ? cfg_.lane_offset_m : 0.0;
  // Right of the direction of travel: (cos b, -sin b) in (east, north).
  EastNorth q{p.snapped.east_m + lane * std::cos(p.bearing_rad),
              p.snapped.north_m - lane * std::sin(p.bearing_rad)};
  // The world differs from the map by a smooth error field.
  const double k = 2.0 * kPi / cfg_.map_error_wavelength_m;
  q.east_m += cfg_.map_error_m * std::sin(k * p.snapped.north_m + err_phase_[0]) *
              std::cos(0.7 * k * p.snapped.east_m + err_phase_[1]);
  q.north_m += cfg_.map_error_m * std::sin(0.8 * k * p.snapped.east_m + err_phase_[2]) *
               std::cos(1.1 * k * p.snapped.north_m + err_phase_[3]);
  return q;
}

double RoadDrive::turnAngleAtEnd(EdgeIndex e, EdgeIndex next) const {
  const auto a = net_.geometry(e);
  const auto b = net_.geometry(next);
  const double in = std::atan2(a[a.size() - 1].east_m - a[a.size() - 2].east_m,
                               a[a.size() - 1].north_m - a[a.size() - 2].north_m);
  const double out = std::atan2(b[1].east_m - b[0].east_m, b[1].north_m - b[0].north_m);
  return wrapPi(out - in);
}

EdgeIndex RoadDrive::chooseNext(EdgeIndex e) {
  const auto outs = net_.outEdges(net_.edge(e).to);
  std::vector<double> w;
  std::vector<EdgeIndex> options;
  const bool from_main = in_main_[e.value()];
  forEachNext(net_, e, [&](EdgeIndex n) {
    if (from_main && !in_main_[n.value()]) return;  // a road that leads out of the map
    options.push_back(n);
    w.push_back(classWeight(net_.edge(n).road_class, cfg_.prefer_highways, cfg_.prefer_links));
  });
  if (options.empty()) return outs.empty() ? e : outs[0];  // off the main part: anything on
  std::discrete_distribution<std::size_t> d(w.begin(), w.end());
  return options[d(rng_)];
}

void RoadDrive::extendRoute() {
  // The route reaches far enough ahead for the look-ahead and the braking distance.
  double ahead = net_.edge(route_[cursor_]).length_m - offset_m_;
  for (std::size_t k = cursor_ + 1; k < route_.size(); ++k) ahead += net_.edge(route_[k]).length_m;
  while (ahead < kRouteAheadM || route_.size() < cursor_ + 3) {
    route_.push_back(chooseNext(route_.back()));
    ahead += net_.edge(route_.back()).length_m;
  }
}

double RoadDrive::bearingAhead(double dist_m) const {
  double off = offset_m_ + dist_m;
  std::size_t k = cursor_;
  while (off > net_.edge(route_[k]).length_m && k + 1 < route_.size()) {
    off -= net_.edge(route_[k]).length_m;
    ++k;
  }
  return maps::pointAlongEdge(net_, route_[k], std::min(off, net_.edge(route_[k]).length_m))
      .bearing_rad;
}

double RoadDrive::targetSpeed() const {
  const EdgeIndex cur = route_[cursor_];
  const double left_on_edge = net_.edge(cur).length_m - offset_m_;
  // The road's limit, slowing for a sharp turn or a stop at the next junction.
  double target = speedLimit(cur);
  const EdgeIndex next = route_[cursor_ + 1];
  const double turn = std::abs(turnAngleAtEnd(cur, next));
  double end_speed =
      turn > degToRad(30.0) ? cfg_.turn_speed_mps : std::min(target, speedLimit(next));
  if (stopping_) end_speed = 0.0;
  target = std::min(target, std::sqrt(end_speed * end_speed +
                                      2.0 * cfg_.brake_mps2 * std::max(left_on_edge - 2.0, 0.0)));
  // Curves within and across edges: keep the lateral acceleration under a_lat on the tightest
  // bend of the next 60 m (radius = 15 m of path / its change of bearing).
  for (double d0 = 0.0; d0 < 60.0; d0 += 5.0) {
    const double turn_rad = std::abs(wrapPi(bearingAhead(d0 + 15.0) - bearingAhead(d0)));
    if (turn_rad < 1e-3) continue;
    const double v_curve = std::sqrt(cfg_.lateral_accel_mps2 * 15.0 / turn_rad);
    // Reachable by braking from here over d0 metres.
    target = std::min(target, std::sqrt(v_curve * v_curve + 2.0 * cfg_.brake_mps2 * d0));
  }
  return target;
}

void RoadDrive::updateSpeed(double dt_s) {
  const bool stopped = stop_left_s_ > 0.0;  // waiting at a stop
  if (stopped) stop_left_s_ -= dt_s;
  const double target = stopped ? 0.0 : targetSpeed();
  const double dv =
      std::clamp(target - s_.speed_mps, -cfg_.brake_mps2 * dt_s, cfg_.accel_mps2 * dt_s);
  s_.speed_mps = std::max(0.0, s_.speed_mps + dv);
  const double left_on_edge = net_.edge(route_[cursor_]).length_m - offset_m_;
  if (stopping_ && left_on_edge < 3.0 && s_.speed_mps < 0.5) {
    s_.speed_mps = 0.0;
    stopping_ = false;
    stop_left_s_ = std::uniform_real_distribution<double>(cfg_.min_stop_s, cfg_.max_stop_s)(rng_);
  }
}

double RoadDrive::steerRateRad(double dt_s) const {
  // Towards a look-ahead point on the lane (pure pursuit).
  double la = std::max(6.0, 0.9 * s_.speed_mps) + offset_m_;
  std::size_t k = cursor_;
  while (la > net_.edge(route_[k]).length_m && k + 1 < route_.size()) {
    la -= net_.edge(route_[k]).length_m;
    ++k;
  }
  const EastNorth target_pt = lanePoint(route_[k], std::min(la, net_.edge(route_[k]).length_m));
  const double desired = std::atan2(target_pt.east_m - s_.east_m, target_pt.north_m - s_.north_m);
  const double h = degToRad(s_.heading_deg);
  // A car turns no tighter than its minimum radius: no yawing on the spot.
  const double max_rate =
      std::min(degToRad(cfg_.max_yaw_rate_dps), s_.speed_mps / cfg_.min_turn_radius_m);
  if (s_.speed_mps <= 0.05) return 0.0;
  return std::clamp(wrapPi(desired - h) / std::max(dt_s, 0.2), -max_rate, max_rate);
}

const TruthState& RoadDrive::step(double dt_s) {
  s_.time_s += dt_s;
  extendRoute();
  updateSpeed(dt_s);
  // Progress along the path, then steer.
  const double d = s_.speed_mps * dt_s;
  offset_m_ += d;
  while (offset_m_ >= net_.edge(route_[cursor_]).length_m) {
    offset_m_ -= net_.edge(route_[cursor_]).length_m;
    ++cursor_;
    stopping_ = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < cfg_.stop_probability;
  }
  const double rate = steerRateRad(dt_s);
  const double h = degToRad(s_.heading_deg);
  const double h_mid = h + 0.5 * rate * dt_s;
  s_.east_m += d * std::sin(h_mid);
  s_.north_m += d * std::cos(h_mid);
  s_.distance_m += d;
  s_.heading_deg = wrap360Deg(radToDeg(h + rate * dt_s));
  s_.yaw_rate_dps = radToDeg(rate);
  return s_;
}

}  // namespace nav::sim
