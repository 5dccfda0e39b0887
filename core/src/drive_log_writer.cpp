#include <charconv>
#include <stdexcept>

#include "nav/core/drive_log.hpp"

namespace nav {

void appendNumber(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, res.ptr);
}

DriveLogWriter::DriveLogWriter(std::ostream& out, std::vector<DriveColumn> columns)
    : out_(out), columns_(std::move(columns)) {
  if (columns_.empty() || columns_.front() != DriveColumn::kTime) {
    throw std::invalid_argument("DriveLogWriter: the first column must be time_s");
  }
  out_ << "# drive-log v1\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) out_ << ',';
    out_ << driveLogColumnName(columns_[i]);
  }
  out_ << '\n';
}

void DriveLogWriter::write(const DriveLogRow& row) {
  buffer_.clear();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) buffer_.push_back(',');
    if (row.has(columns_[i])) appendNumber(buffer_, row.value(columns_[i]));
  }
  buffer_.push_back('\n');
  out_ << buffer_;
}

}  // namespace nav
