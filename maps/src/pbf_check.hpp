#pragma once
// A structural check of an .osm.pbf file before libosmium parses it: every blob header is read
// (a 4-byte big-endian size, then a BlobHeader message: its type and the size of the blob that
// follows) and the blobs are skipped. libosmium compares the type with strncmp even when it is
// missing (a null pointer: undefined behaviour, found by fuzz_osm_pbf); a file whose headers
// are broken is refused here instead, with where. O(number of blobs) reads, no decompression.
#include <string>

namespace nav::maps {

/// Throws InputError (naming the file and the byte offset) if a blob header is malformed.
void checkPbfBlobHeaders(const std::string& path);

}  // namespace nav::maps
