// libFuzzer: the drive-log reader on gzip files: the input is compressed, then (so that
// truncated and corrupt streams are met too) its tail is cut by the input's first byte.
#include <zlib.h>

#include <vector>

#include "fuzz_input.hpp"
#include "nav/core/drive_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t cut = data[0] % 8;
  uLongf packed_size = compressBound(static_cast<uLong>(size)) + 32;
  std::vector<std::uint8_t> packed(packed_size);
  // A gzip stream: deflate with the gzip wrapper (window bits 15 + 16).
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return 0;
  z.next_in = const_cast<Bytef*>(data + 1);
  z.avail_in = static_cast<uInt>(size - 1);
  z.next_out = packed.data();
  z.avail_out = static_cast<uInt>(packed.size());
  deflate(&z, Z_FINISH);
  packed_size = z.total_out;
  deflateEnd(&z);
  const std::size_t kept = packed_size > cut ? packed_size - cut : 0;
  return nav::fuzz::readInput(packed.data(), kept, ".csv.gz", [](const std::string& path) {
    nav::DriveLogReader reader(path);
    nav::DriveLogRow row;
    while (reader.next(row)) {
    }
  });
}
