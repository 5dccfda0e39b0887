#include "nav/maps/road_class.hpp"

#include <array>

namespace nav::maps {
namespace {
constexpr std::array<std::string_view, kRoadClassCount> kNames = {
    "motorway",     "trunk",          "primary",       "secondary",     "tertiary",
    "unclassified", "residential",    "living_street", "motorway_link", "trunk_link",
    "primary_link", "secondary_link", "tertiary_link", "service"};
}  // namespace

std::string_view roadClassName(RoadClass c) { return kNames[static_cast<std::size_t>(c)]; }

std::optional<RoadClass> roadClassFromHighway(std::string_view highway, bool include_service) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == highway) {
      const auto c = static_cast<RoadClass>(i);
      if (c == RoadClass::kService && !include_service) return std::nullopt;
      return c;
    }
  }
  return std::nullopt;
}

}  // namespace nav::maps
