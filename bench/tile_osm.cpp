// tile_osm: a large OSM file made of copies of a small one, for the country-size benchmarks
// (bench/large_map.sh). Copy k of N lies k columns east and k rows north on a grid
// (`--step-deg`, default 0.1 deg, so the copies do not overlap), every node, way and relation
// with a fresh id (id + k * stride, stride above the input's largest id), references shifted
// alike. Output: all nodes, then all ways, then all relations, each by copy (what a one-pass
// location handler needs).
//   tile_osm IN.osm.pbf OUT.osm.pbf COPIES [--columns C] [--step-deg D]
#include <osmium/io/any_input.hpp>
#include <osmium/io/any_output.hpp>
#include <osmium/memory/buffer.hpp>
#include <osmium/osm.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

struct Layout {
  int copies = 1;
  int columns = 1;
  double step_deg = 0.1;
  osmium::object_id_type stride = 0;
};

/// Appends copy `k` of every object of `type` in `in` to `out`.
void appendCopy(const osmium::memory::Buffer& in, osmium::item_type type, int k, const Layout& l,
                osmium::memory::Buffer& out) {
  const osmium::object_id_type shift = k * l.stride;
  const double dlon = (k % l.columns) * l.step_deg;
  const double dlat = (k / l.columns) * l.step_deg;
  for (const osmium::OSMObject& o : in.select<osmium::OSMObject>()) {
    if (o.type() != type) continue;
    auto& copy = out.add_item(o);
    out.commit();
    copy.set_id(o.id() + shift);
    if (type == osmium::item_type::node) {
      auto& n = static_cast<osmium::Node&>(copy);
      const osmium::Location at = n.location();
      if (at.valid()) n.set_location(osmium::Location(at.lon() + dlon, at.lat() + dlat));
    } else if (type == osmium::item_type::way) {
      for (osmium::NodeRef& r : static_cast<osmium::Way&>(copy).nodes()) r.set_ref(r.ref() + shift);
    } else {
      for (osmium::RelationMember& m : static_cast<osmium::Relation&>(copy).members()) {
        m.set_ref(m.ref() + shift);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: tile_osm IN OUT COPIES [--columns C] [--step-deg D]\n");
    return 2;
  }
  Layout l;
  l.copies = std::atoi(argv[3]);
  l.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(l.copies))));
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--columns") l.columns = std::atoi(argv[i + 1]);
    if (flag == "--step-deg") l.step_deg = std::atof(argv[i + 1]);
  }
  if (l.copies < 1 || l.columns < 1 || !(l.step_deg > 0.0)) {
    std::fprintf(stderr, "tile_osm: bad COPIES, --columns or --step-deg\n");
    return 2;
  }
  osmium::io::Reader reader(argv[1]);
  osmium::memory::Buffer in(1024 * 1024, osmium::memory::Buffer::auto_grow::yes);
  osmium::object_id_type max_id = 0;
  while (osmium::memory::Buffer b = reader.read()) {
    for (const osmium::OSMObject& o : b.select<osmium::OSMObject>()) {
      max_id = std::max(max_id, o.id());
      in.add_item(o);
      in.commit();
    }
  }
  reader.close();
  l.stride = static_cast<osmium::object_id_type>(
      std::pow(10.0, std::ceil(std::log10(static_cast<double>(max_id + 1)))));
  osmium::io::Header header;
  header.set("generator", "navigator tile_osm");
  osmium::io::Writer writer(argv[2], header, osmium::io::overwrite::allow);
  std::size_t objects = 0;
  for (auto type : {osmium::item_type::node, osmium::item_type::way, osmium::item_type::relation}) {
    for (int k = 0; k < l.copies; ++k) {
      osmium::memory::Buffer out(in.committed() + 1024, osmium::memory::Buffer::auto_grow::yes);
      appendCopy(in, type, k, l, out);
      for (const auto& o : out.select<osmium::OSMObject>()) {
        (void)o;
        ++objects;
      }
      writer(std::move(out));
    }
  }
  writer.close();
  std::printf("tile_osm: %d copies of %s (id stride %lld, %.3f deg apart) -> %s: %zu objects\n",
              l.copies, argv[1], static_cast<long long>(l.stride), l.step_deg, argv[2], objects);
  return 0;
}
