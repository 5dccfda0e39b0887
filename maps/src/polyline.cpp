#include "nav/maps/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nav::maps {

double polylineLength(std::span<const EastNorth> line) {
  double len = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    len += std::hypot(line[i].east_m - line[i - 1].east_m, line[i].north_m - line[i - 1].north_m);
  }
  return len;
}

PolylineProjection projectOntoPolyline(std::span<const EastNorth> line, const EastNorth& p) {
  PolylineProjection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  double walked = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const EastNorth& a = line[i - 1];
    const EastNorth& b = line[i];
    const double dx = b.east_m - a.east_m, dy = b.north_m - a.north_m;
    const double len2 = dx * dx + dy * dy;
    const double len = std::sqrt(len2);
    double u =
        len2 > 0.0 ? ((p.east_m - a.east_m) * dx + (p.north_m - a.north_m) * dy) / len2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const EastNorth q{a.east_m + u * dx, a.north_m + u * dy};
    const double d = std::hypot(p.east_m - q.east_m, p.north_m - q.north_m);
    if (d < best.distance_m) {
      best.distance_m = d;
      best.offset_m = walked + u * len;
      best.point = q;
      best.bearing_rad = std::atan2(dx, dy);
      // Cross product of the direction with (p - a): negative means p is to the right.
      const double cross = dx * (p.north_m - a.north_m) - dy * (p.east_m - a.east_m);
      best.cross_track_m = cross > 0.0 ? -d : d;
    }
    walked += len;
  }
  return best;
}

PolylineProjection pointAtOffset(std::span<const EastNorth> line, double offset_m) {
  PolylineProjection r;
  double walked = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const EastNorth& a = line[i - 1];
    const EastNorth& b = line[i];
    const double dx = b.east_m - a.east_m, dy = b.north_m - a.north_m;
    const double len = std::hypot(dx, dy);
    const bool last = i + 1 == line.size();
    if (offset_m <= walked + len || last) {
      const double u = len > 0.0 ? std::clamp((offset_m - walked) / len, 0.0, 1.0) : 0.0;
      r.point = {a.east_m + u * dx, a.north_m + u * dy};
      r.offset_m = walked + u * len;
      r.bearing_rad = std::atan2(dx, dy);
      return r;
    }
    walked += len;
  }
  if (!line.empty()) r.point = line.front();
  return r;
}

}  // namespace nav::maps
