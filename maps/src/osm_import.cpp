#include "nav/maps/osm_import.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <optional>
#include <osmium/handler.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>
#include <unordered_map>

#include "nav/core/input_error.hpp"
#include "pbf_check.hpp"

namespace nav::maps {
namespace {

struct RawWay {
  OsmWayId id;
  std::vector<OsmNodeId> nodes;
  std::vector<LatLon> points;
  Oneway oneway;
  RoadClass road_class;
  std::string name;
  double maxspeed_kph;
  int lanes;
  bool tunnel;
};

bool isOneOf(const char* v, std::initializer_list<const char*> options) {
  if (!v) return false;
  for (const char* o : options) {
    if (std::strcmp(v, o) == 0) return true;
  }
  return false;
}

Oneway onewayOf(const osmium::TagList& tags, RoadClass cls) {
  const char* ow = tags["oneway"];
  if (isOneOf(ow, {"yes", "true", "1"})) return Oneway::kForward;
  if (isOneOf(ow, {"-1", "reverse"})) return Oneway::kBackward;
  if (isOneOf(ow, {"no", "false", "0"})) return Oneway::kBoth;
  if (isOneOf(tags["junction"], {"roundabout", "circular"})) return Oneway::kForward;
  if (cls == RoadClass::kMotorway || cls == RoadClass::kMotorwayLink) return Oneway::kForward;
  return Oneway::kBoth;
}

/// OSM `lanes`: a whole number of lanes, 1..kMaxLanes (the first of "2;3"), else 0 (unknown).
int lanesOf(const char* v) {
  if (!v) return 0;
  int n = 0;
  const auto r = std::from_chars(v, v + std::strlen(v), n);
  return r.ec == std::errc() && n >= 1 && n <= kMaxLanes ? n : 0;
}

double maxspeedOf(const char* v) {
  if (!v) return 0.0;
  double x = 0.0;
  const char* end = v + std::strlen(v);
  const auto r = std::from_chars(v, end, x);
  if (r.ec != std::errc() || x <= 0.0) return 0.0;
  return std::strstr(r.ptr, "mph") ? x * 1.609344 : x;
}

/// A restriction's from way, via node and to way; nullopt when one is missing or the via is a
/// way (not supported).
std::optional<TurnRestriction> restrictionMembers(const osmium::Relation& r) {
  TurnRestriction t;
  bool from = false, via = false, to = false;
  for (const osmium::RelationMember& m : r.members()) {
    const bool way = m.type() == osmium::item_type::way;
    if (std::strcmp(m.role(), "from") == 0 && way) {
      t.from_way = OsmWayId(m.ref());
      from = true;
    } else if (std::strcmp(m.role(), "to") == 0 && way) {
      t.to_way = OsmWayId(m.ref());
      to = true;
    } else if (std::strcmp(m.role(), "via") == 0) {
      if (m.type() != osmium::item_type::node) return std::nullopt;
      t.via_node = OsmNodeId(m.ref());
      via = true;
    }
  }
  if (!from || !via || !to) return std::nullopt;
  return t;
}

/// The road class of a way the navigator drives on, nothing for any other way.
std::optional<RoadClass> drivableClass(const osmium::Way& w, const OsmImportOptions& opt) {
  const char* hw = w.tags()["highway"];
  if (!hw) return std::nullopt;
  const auto cls = roadClassFromHighway(hw, opt.include_service);
  if (!cls || isOneOf(w.tags()["area"], {"yes"})) return std::nullopt;
  return cls;
}

/// First pass: the ids of every node of a drivable way, sorted, each once.
class NeededNodes : public osmium::handler::Handler {
 public:
  explicit NeededNodes(const OsmImportOptions& opt) : opt_(opt) {}
  void way(const osmium::Way& w) {
    if (!drivableClass(w, opt_)) return;
    for (const osmium::NodeRef& nr : w.nodes()) ids.push_back(nr.ref());
  }
  void finish() {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    ids.shrink_to_fit();
  }
  std::vector<osmium::object_id_type> ids;

 private:
  const OsmImportOptions& opt_;
};

/// Second pass: the locations of the needed nodes only (16 bytes each, not per node of the
/// file), given to the drivable ways' node references.
class NeededLocations : public osmium::handler::Handler {
 public:
  explicit NeededLocations(const std::vector<osmium::object_id_type>& ids)
      : ids_(ids), at_(ids.size()) {}
  void node(const osmium::Node& n) {
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), n.id());
    if (it != ids_.end() && *it == n.id())
      at_[static_cast<std::size_t>(it - ids_.begin())] = n.location();
  }
  void way(osmium::Way& w) {
    for (osmium::NodeRef& nr : w.nodes()) {
      const auto it = std::lower_bound(ids_.begin(), ids_.end(), nr.ref());
      nr.set_location(it != ids_.end() && *it == nr.ref()
                          ? at_[static_cast<std::size_t>(it - ids_.begin())]
                          : osmium::Location());
    }
  }

 private:
  const std::vector<osmium::object_id_type>& ids_;
  std::vector<osmium::Location> at_;
};

class RoadHandler : public osmium::handler::Handler {
 public:
  RoadHandler(const OsmImportOptions& opt, OsmImportStats& stats) : opt_(opt), stats_(stats) {}

  void node(const osmium::Node&) { ++stats_.nodes_read; }

  void way(const osmium::Way& w) {
    ++stats_.ways_read;
    const auto cls = drivableClass(w, opt_);
    if (!cls) return;
    ++stats_.drivable_ways;
    // Runs of nodes with a location: an extract cuts ways at its border.
    RawWay cur;
    auto flush = [&]() {
      if (cur.nodes.size() >= 2) ways.push_back(cur);
      cur.nodes.clear();
      cur.points.clear();
    };
    cur.id = OsmWayId(w.id());
    cur.road_class = *cls;
    cur.oneway = onewayOf(w.tags(), *cls);
    const char* name = w.tags()["name"];
    cur.name = name ? name : (w.tags()["ref"] ? w.tags()["ref"] : "");
    cur.maxspeed_kph = maxspeedOf(w.tags()["maxspeed"]);
    cur.lanes = lanesOf(w.tags()["lanes"]);
    cur.tunnel = isOneOf(w.tags()["tunnel"], {"yes", "building_passage", "covered"}) ||
                 isOneOf(w.tags()["covered"], {"yes"});
    for (const osmium::NodeRef& nr : w.nodes()) {
      if (!nr.location().valid()) {
        ++stats_.missing_nodes;
        flush();
        continue;
      }
      if (!cur.nodes.empty() && cur.nodes.back().value() == nr.ref()) continue;  // duplicate
      cur.nodes.emplace_back(nr.ref());
      cur.points.push_back({nr.location().lat(), nr.location().lon()});
    }
    flush();
  }

  void relation(const osmium::Relation& r) {
    if (!isOneOf(r.tags()["type"], {"restriction"})) return;
    const char* kind = r.tags()["restriction"];
    if (!kind) kind = r.tags()["restriction:motorcar"];
    if (!kind) return;
    const bool only = std::strncmp(kind, "only_", 5) == 0;
    const bool no = std::strncmp(kind, "no_", 3) == 0;
    std::optional<TurnRestriction> t = restrictionMembers(r);
    if ((!only && !no) || !t) {
      ++stats_.restrictions_skipped;
      return;
    }
    t->only = only;
    restrictions.push_back(*t);
  }

  std::vector<RawWay> ways;
  std::vector<TurnRestriction> restrictions;

 private:
  const OsmImportOptions& opt_;
  OsmImportStats& stats_;
};

std::uint64_t fileSize(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
}

/// The process's open file descriptors.
std::vector<int> openDescriptors() {
  std::vector<int> fds;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    int fd = -1;
    const std::string name = e.path().filename().string();
    std::from_chars(name.data(), name.data() + name.size(), fd);
    fds.push_back(fd);
  }
  // The listing's own descriptor was among them and is closed now.
  std::erase_if(fds, [](int fd) { return fd < 0 || ::fcntl(fd, F_GETFD) == -1; });
  return fds;
}

/// libosmium's PBF parser closes the input only when it reaches the end: a file that fails to
/// parse leaves its descriptor open (one per failed import, which an embedder would run out
/// of). Closes the descriptors opened since `before` that still name the input file.
void closeLeakedInput(const std::vector<int>& before, const struct stat& input) {
  for (int fd : openDescriptors()) {
    if (fd < 0 || std::find(before.begin(), before.end(), fd) != before.end()) continue;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_dev == input.st_dev && st.st_ino == input.st_ino) {
      ::close(fd);
    }
  }
}

/// Reads the file twice: the drivable ways' node ids, then everything through `handler` with
/// those nodes' locations added to the ways. Memory follows the road network's nodes, not the
/// file's (a country's extract has ten times more nodes than its roads use).
void readOsmFile(const std::string& path, const struct stat& input, RoadHandler& handler,
                 const OsmImportOptions& opt, const ProgressFn& progress) {
  const std::vector<int> fds_before = openDescriptors();
  try {
    const double size = static_cast<double>(std::max<std::uint64_t>(fileSize(path), 1));
    NeededNodes needed(opt);
    osmium::io::Reader ways(path, osmium::osm_entity_bits::way);
    while (osmium::memory::Buffer buffer = ways.read()) {
      osmium::apply(buffer, needed);
      if (progress) progress(0.3 * static_cast<double>(ways.offset()) / size);
    }
    ways.close();
    needed.finish();
    NeededLocations locations(needed.ids);
    osmium::io::Reader reader(path);
    while (osmium::memory::Buffer buffer = reader.read()) {
      osmium::apply(buffer, locations, handler);
      if (progress) progress(0.3 + 0.7 * static_cast<double>(reader.offset()) / size);
    }
    reader.close();
  } catch (const InputError&) {
    closeLeakedInput(fds_before, input);
    throw;
  } catch (const std::exception& e) {
    closeLeakedInput(fds_before, input);
    throw InputError(path, 0, std::string("not a readable OpenStreetMap file: ") + e.what());
  } catch (...) {  // an interruption thrown by `progress`
    closeLeakedInput(fds_before, input);
    throw;
  }
}

}  // namespace

RoadNetworkData importOsm(const std::string& path, const OsmImportOptions& opt,
                          OsmImportStats& stats, const ProgressFn& progress) {
  stats = {};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, 0, "cannot open the file");
  if (osmium::io::File(path).format() == osmium::io::file_format::pbf) checkPbfBlobHeaders(path);
  RoadHandler handler(opt, stats);
  readOsmFile(path, st, handler, opt, progress);
  if (stats.ways_read == 0 && stats.nodes_read == 0) {
    throw InputError(path, 0, "no OpenStreetMap data in the file");
  }

  // Intersections: nodes used more than once (ends count twice, so every end splits).
  std::unordered_map<std::int64_t, std::uint32_t> uses;
  uses.reserve(handler.ways.size() * 8);
  for (const RawWay& w : handler.ways) {
    for (const OsmNodeId& n : w.nodes) ++uses[n.value()];
    ++uses[w.nodes.front().value()];
    ++uses[w.nodes.back().value()];
  }
  RoadNetworkData out;
  const auto& geod = GeographicLib::Geodesic::WGS84();
  for (const RawWay& w : handler.ways) {
    std::size_t start = 0;
    for (std::size_t i = 1; i < w.nodes.size(); ++i) {
      if (i + 1 < w.nodes.size() && uses[w.nodes[i].value()] < 2) continue;
      RoadRecord r;
      r.way_id = w.id;
      r.node_ids.assign(w.nodes.begin() + static_cast<std::ptrdiff_t>(start),
                        w.nodes.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      r.points.assign(w.points.begin() + static_cast<std::ptrdiff_t>(start),
                      w.points.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      for (std::size_t k = 1; k < r.points.size(); ++k) {
        double s12 = 0.0;
        geod.Inverse(r.points[k - 1].lat_deg, r.points[k - 1].lon_deg, r.points[k].lat_deg,
                     r.points[k].lon_deg, s12);
        r.length_m += s12;
      }
      r.oneway = w.oneway;
      r.road_class = w.road_class;
      r.name = w.name;
      r.maxspeed_kph = w.maxspeed_kph;
      r.lanes = w.lanes;
      r.tunnel = w.tunnel;
      out.roads.push_back(std::move(r));
      start = i;
    }
  }
  out.restrictions = std::move(handler.restrictions);
  stats.roads = out.roads.size();
  stats.restrictions = out.restrictions.size();
  return out;
}

}  // namespace nav::maps
