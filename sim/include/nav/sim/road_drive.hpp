#pragma once
/// @file road_drive.hpp
/// A simulated drive on a real road network: a random route (no U-turns but at dead ends,
/// bigger roads preferred), a speed profile (limits by road class or maxspeed, slowing for
/// turns, stops at some junctions) and a car that steers (pure pursuit) along its lane: offset
/// to the right of a two-way road's centreline, on a road that lies a few metres off the map
/// (a smooth map error), so the map the engine reads is imperfect, as in life.

#include <cstdint>
#include <random>
#include <vector>

#include "nav/maps/road_network.hpp"
#include "nav/sim/urban_drive.hpp"

namespace nav::sim {

struct RoadDriveConfig {
  double lane_offset_m = 1.75;  ///< right of the centreline of two-way roads
  double map_error_m = 2.5;     ///< amplitude of the smooth map error
  double map_error_wavelength_m = 600.0;
  double accel_mps2 = 1.5;
  double brake_mps2 = 2.0;
  double turn_speed_mps = 6.0;     ///< at junctions turning more than 30 degrees
  double stop_probability = 0.15;  ///< at a junction
  double min_stop_s = 5.0, max_stop_s = 25.0;
  double max_yaw_rate_dps = 60.0;
  double lateral_accel_mps2 = 2.0;  ///< comfort limit on bends
  double min_turn_radius_m = 5.5;
  bool prefer_highways = false;
  /// Take ramps and slip roads (motorway_link ... tertiary_link) wherever one leaves, and fast
  /// roads otherwise: exits, entries and frontage roads, where parallel roads split at shallow
  /// angles (issue 12's hard case).
  bool prefer_links = false;
};

/// The edges of the largest strongly connected part of the network's edge graph (a step from
/// an edge onto one the car may take next, a dead end's turn round included): from any of them
/// the car can reach every other. An extract cut at its border leaves one-way roads that lead
/// out and never back; a simulated drive keeps to this part, so it never has to leave the map.
std::vector<bool> mainComponent(const maps::RoadNetwork& net);

class RoadDrive {
 public:
  RoadDrive(const maps::RoadNetwork& net, const RoadDriveConfig& cfg, std::uint64_t seed);
  /// Advances by dt_s. Truth positions are in the network's frame.
  const TruthState& step(double dt_s);
  const TruthState& state() const { return s_; }
  /// Edges driven so far, in order, the first and the current one included (the route grows
  /// with the drive: about one edge per 100 m).
  std::vector<EdgeIndex> drivenEdges() const {
    return {route_.begin(), route_.begin() + static_cast<std::ptrdiff_t>(cursor_ + 1)};
  }
  /// Offset along the first edge where the drive began.
  double startOffsetM() const { return start_offset_m_; }
  /// The car is in a tunnel: no GPS.
  bool inTunnel() const { return net_.edge(route_[cursor_]).tunnel; }
  /// Offset along the current edge.
  double offsetM() const { return offset_m_; }

 private:
  EdgeIndex chooseNext(EdgeIndex e);
  double speedLimit(EdgeIndex e) const;
  EastNorth lanePoint(EdgeIndex e, double offset) const;
  double turnAngleAtEnd(EdgeIndex e, EdgeIndex next) const;
  /// Chooses edges on until the route reaches kRouteAheadM past the car.
  void extendRoute();
  /// The path's bearing `dist_m` ahead of the car, radians.
  double bearingAhead(double dist_m) const;
  /// The speed the driver aims at now: limits, the next junction, bends, stops.
  double targetSpeed() const;
  void updateSpeed(double dt_s);
  /// Pure pursuit of a look-ahead point on the lane, within the car's yaw limits.
  double steerRateRad(double dt_s) const;

  static constexpr double kRouteAheadM = 300.0;

  const maps::RoadNetwork& net_;
  RoadDriveConfig cfg_;
  std::mt19937_64 rng_;
  std::vector<bool> in_main_;  ///< mainComponent() of the network
  TruthState s_;
  std::vector<EdgeIndex> route_;
  std::size_t cursor_ = 0;  ///< index in route_ of the current edge
  double offset_m_ = 0.0;   ///< along the current edge (path progress)
  double start_offset_m_ = 0.0;
  double stop_left_s_ = 0.0;
  bool stopping_ = false;
  double err_phase_[4] = {};
};

}  // namespace nav::sim
