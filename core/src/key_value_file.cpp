#include "nav/core/key_value_file.hpp"

#include <filesystem>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"

namespace nav {

KeyValueFile readKeyValueFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "is a directory");
  LineInput in(path);
  KeyValueFile f;
  std::string line;
  while (in.getline(line)) {
    const std::size_t n = in.lineNumber();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) f.first_line = line;
    const std::string text = trimSpaces(line.substr(0, line.find('#')));
    if (text.empty()) continue;
    const auto eq = text.find('=');
    if (eq == std::string::npos) throw InputError(path, n, "expected 'key = value'");
    f.entries.push_back({trimSpaces(text.substr(0, eq)), trimSpaces(text.substr(eq + 1)), n});
  }
  return f;
}

}  // namespace nav
