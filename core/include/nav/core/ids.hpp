#pragma once
/// @file ids.hpp
/// Distinct id types, so an OSM id cannot be passed where a dense index is meant.

#include <compare>
#include <cstdint>
#include <functional>

namespace nav {

/// A strongly typed integer id. `Tag` makes each alias a distinct type.
template <typename Tag, typename Rep>
class StrongId {
 public:
  using rep_type = Rep;
  constexpr StrongId() = default;
  constexpr explicit StrongId(Rep v) : value_(v) {}
  constexpr Rep value() const { return value_; }
  constexpr auto operator<=>(const StrongId&) const = default;

 private:
  Rep value_{};
};

struct OsmNodeIdTag {};
struct OsmWayIdTag {};
struct EdgeIndexTag {};
struct NodeIndexTag {};

/// An OpenStreetMap node id.
using OsmNodeId = StrongId<OsmNodeIdTag, std::int64_t>;
/// An OpenStreetMap way id.
using OsmWayId = StrongId<OsmWayIdTag, std::int64_t>;
/// A dense index of a directed graph edge in a loaded road network.
using EdgeIndex = StrongId<EdgeIndexTag, std::uint32_t>;
/// A dense index of a graph node (an intersection or a road end) in a loaded road network.
using NodeIndex = StrongId<NodeIndexTag, std::uint32_t>;

}  // namespace nav

template <typename Tag, typename Rep>
struct std::hash<nav::StrongId<Tag, Rep>> {
  std::size_t operator()(const nav::StrongId<Tag, Rep>& id) const noexcept {
    return std::hash<Rep>{}(id.value());
  }
};
