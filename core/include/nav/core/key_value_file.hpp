#pragma once
/// @file key_value_file.hpp
/// `key = value` text files (the run configuration, the engine's state file): one setting per
/// line, `#` starts a comment, blank lines are skipped, spaces around key and value trimmed.

#include <cstddef>
#include <string>
#include <vector>

namespace nav {

struct KeyValueEntry {
  std::string key;
  std::string value;
  std::size_t line = 0;  ///< 1-based, comment lines counted
};

struct KeyValueFile {
  std::string first_line;  ///< the first line as it is (a format's magic line)
  std::vector<KeyValueEntry> entries;
};

/// Reads `path`. Throws InputError naming the file (and the line) when it cannot be opened, is a
/// directory, or has a line that is not `key = value`.
KeyValueFile readKeyValueFile(const std::string& path);

}  // namespace nav
