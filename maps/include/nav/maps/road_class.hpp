#pragma once
/// @file road_class.hpp
/// The OSM highway classes a car can drive, as the map keeps them.

#include <cstdint>
#include <optional>
#include <string_view>

namespace nav::maps {

enum class RoadClass : std::uint8_t {
  kMotorway,
  kTrunk,
  kPrimary,
  kSecondary,
  kTertiary,
  kUnclassified,
  kResidential,
  kLivingStreet,
  kMotorwayLink,
  kTrunkLink,
  kPrimaryLink,
  kSecondaryLink,
  kTertiaryLink,
  kService,
  kCount
};

inline constexpr std::size_t kRoadClassCount = static_cast<std::size_t>(RoadClass::kCount);

/// The most lanes a road may have in the map (OSM `lanes` above it is taken for a tagging error).
inline constexpr int kMaxLanes = 16;

/// The OSM `highway` value of a class ("motorway", "primary_link", ...).
std::string_view roadClassName(RoadClass c);
/// The class of an OSM `highway` value, or nullopt when a car does not drive it (footway,
/// cycleway, track, ...). `service` only when `include_service`.
std::optional<RoadClass> roadClassFromHighway(std::string_view highway, bool include_service);

}  // namespace nav::maps
