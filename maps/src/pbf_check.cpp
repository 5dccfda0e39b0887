#include "pbf_check.hpp"

#include <cstdint>
#include <fstream>
#include <protozero/pbf_reader.hpp>
#include <string>

#include "nav/core/input_error.hpp"

namespace nav::maps {
namespace {

// The limits of the OSM PBF format (and libosmium's).
constexpr std::uint32_t kMaxBlobHeaderBytes = 64u * 1024u;
constexpr std::int32_t kMaxBlobBytes = 32 * 1024 * 1024;

struct BlobHeader {
  std::string type;
  std::int32_t datasize = 0;
};

/// The BlobHeader message: type (1, string), indexdata (2, bytes), datasize (3, int32).
bool parseBlobHeader(const std::string& bytes, BlobHeader& h) {
  try {
    protozero::pbf_reader m(bytes);
    while (m.next()) {
      if (m.tag() == 1 && m.wire_type() == protozero::pbf_wire_type::length_delimited) {
        h.type = m.get_string();
      } else if (m.tag() == 3 && m.wire_type() == protozero::pbf_wire_type::varint) {
        h.datasize = m.get_int32();
      } else {
        m.skip();
      }
    }
  } catch (const protozero::exception&) {
    return false;
  }
  return true;
}

}  // namespace

void checkPbfBlobHeaders(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  const auto bad = [&](std::uint64_t at, const std::string& what) {
    return InputError(path, 0,
                      "not a readable OpenStreetMap file: PBF blob header at byte " +
                          std::to_string(at) + ": " + what);
  };
  std::uint64_t at = 0;
  for (int blob = 0;; ++blob) {
    unsigned char size_bytes[4];
    in.read(reinterpret_cast<char*>(size_bytes), 4);
    if (in.gcount() == 0 && in.eof()) return;  // the end, between blobs
    if (in.gcount() != 4) throw bad(at, "the file ends inside a header's size");
    const std::uint32_t size = (std::uint32_t{size_bytes[0]} << 24) |
                               (std::uint32_t{size_bytes[1]} << 16) |
                               (std::uint32_t{size_bytes[2]} << 8) | std::uint32_t{size_bytes[3]};
    if (size == 0 || size > kMaxBlobHeaderBytes) throw bad(at, "impossible header size");
    std::string header(size, '\0');
    in.read(header.data(), size);
    if (static_cast<std::uint32_t>(in.gcount()) != size) throw bad(at, "the file ends inside it");
    BlobHeader h;
    if (!parseBlobHeader(header, h)) throw bad(at, "not a BlobHeader message");
    const char* expected = blob == 0 ? "OSMHeader" : "OSMData";
    if (h.type != expected) throw bad(at, "type '" + h.type + "', expected " + expected);
    if (h.datasize <= 0 || h.datasize > kMaxBlobBytes) throw bad(at, "impossible blob size");
    in.seekg(h.datasize, std::ios::cur);
    if (!in) throw bad(at, "the file ends inside its blob");
    at += 4u + size + static_cast<std::uint64_t>(h.datasize);
  }
}

}  // namespace nav::maps
