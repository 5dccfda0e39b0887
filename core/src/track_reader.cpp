#include "nav/core/track_reader.hpp"

#include <cmath>
#include <iterator>
#include <utility>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"

namespace nav {
namespace {

constexpr const char* kExtraNames[] = {"heading_sd_deg", "pos_sd_m",  "speed_mps", "gyro_bias_dps",
                                       "mag_off_x",      "mag_off_y", "mag_amp_x", "mag_amp_y",
                                       "odo_scale",      "match_conf"};
static_assert(std::size(kExtraNames) == static_cast<std::size_t>(TrackColumn::kCount));

}  // namespace

TrackCsvReader::TrackCsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_.getline(line_)) fail("the file is empty: no header row");
  ++line_number_;
  if (auto err = splitCsvLine(line_, cells_)) fail(*err);
  columns_ = cells_.size();
  for (int& c : extra_col_) c = -1;
  const std::pair<const char*, int*> named[] = {{"time_s", &time_col_},
                                                {"lat_deg", &lat_col_},
                                                {"lon_deg", &lon_col_},
                                                {"heading_deg", &heading_col_},
                                                {"heading_sd_deg", &heading_sd_col_},
                                                {"pos_sd_m", &pos_sd_col_},
                                                {"source", &source_col_},
                                                {"compass_status", &compass_status_col_},
                                                {"compass_state", &compass_state_col_},
                                                {"gps_status", &gps_status_col_},
                                                {"way_id", &way_col_}};
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const int k = static_cast<int>(i);
    for (const auto& [name, col] : named) {
      if (cells_[i] == name) *col = k;
    }
    for (std::size_t e = 0; e < std::size(kExtraNames); ++e) {
      if (cells_[i] == kExtraNames[e]) extra_col_[e] = k;
    }
  }
  if (time_col_ < 0 || lat_col_ < 0 || lon_col_ < 0 || heading_col_ < 0) {
    fail("the header lacks one of time_s, lat_deg, lon_deg, heading_deg: not a TRACK.csv");
  }
}

void TrackCsvReader::fail(const std::string& problem) const {
  throw InputError(path_, line_number_, problem);
}

bool TrackCsvReader::next(TrackRow& row) {
  do {
    if (!in_.getline(line_)) return false;
    ++line_number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  } while (line_.empty());
  if (auto err = splitCsvLine(line_, cells_)) fail(*err);
  if (cells_.size() != columns_) {
    fail("expected " + std::to_string(columns_) + " cells as in the header, found " +
         std::to_string(cells_.size()));
  }
  const auto number = [&](int col, bool required) {
    const std::string& cell = cells_[static_cast<std::size_t>(col)];
    if (cell.empty()) {
      if (required) fail("time_s is empty");
      return std::nan("");
    }
    const auto v = parseFiniteDouble(cell);
    if (!v) fail("'" + cell + "' is not a finite number");
    return *v;
  };
  row.time_s = number(time_col_, true);
  if (last_time_s_ && row.time_s < *last_time_s_) fail("time_s goes back in time");
  last_time_s_ = row.time_s;
  row.lat_deg = number(lat_col_, false);
  row.lon_deg = number(lon_col_, false);
  row.heading_deg = number(heading_col_, false);
  row.heading_sd_deg = heading_sd_col_ >= 0 ? number(heading_sd_col_, false) : std::nan("");
  row.pos_sd_m = pos_sd_col_ >= 0 ? number(pos_sd_col_, false) : std::nan("");
  for (std::size_t e = 0; e < std::size(kExtraNames); ++e) {
    row.extra[e] = extra_col_[e] >= 0 ? number(extra_col_[e], false) : std::nan("");
  }
  const auto text = [&](int col) {
    return col >= 0 ? cells_[static_cast<std::size_t>(col)] : std::string();
  };
  row.source = text(source_col_);
  row.compass_status = text(compass_status_col_);
  row.compass_state = text(compass_state_col_);
  row.gps_status = text(gps_status_col_);
  row.way_id = 0;
  if (way_col_ >= 0 && !cells_[static_cast<std::size_t>(way_col_)].empty()) {
    const auto w = parseInt64(cells_[static_cast<std::size_t>(way_col_)]);
    if (!w) fail("way_id '" + cells_[static_cast<std::size_t>(way_col_)] + "' is not an OSM id");
    row.way_id = *w;
  }
  row.line = line_number_;
  return true;
}

}  // namespace nav
