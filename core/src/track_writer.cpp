#include "nav/core/track_writer.hpp"

#include <charconv>
#include <cmath>

namespace nav {
namespace {
void cell(std::string& b, double v, int decimals) {
  b.push_back(',');
  if (!std::isfinite(v)) return;
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  b.append(buf, r.ptr);
}
}  // namespace

TrackCsvWriter::TrackCsvWriter(std::ostream& out) : out_(out) {
  out_ << "time_s,lat_deg,lon_deg,heading_deg,heading_sd_deg,pos_sd_m,speed_mps,gyro_bias_dps,"
          "mag_off_x,mag_off_y,mag_amp_x,mag_amp_y,odo_scale,source,way_id,match_conf,compass_state,"
          "compass_status,gps_status\n";
  buffer_.reserve(256);
}

void TrackCsvWriter::write(const Estimate& e) { write(e, Status{}); }

void TrackCsvWriter::write(const Estimate& e, const Status& status) {
  buffer_.clear();
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof(buf), e.time_s, std::chars_format::fixed, 4);
  buffer_.append(buf, r.ptr);
  cell(buffer_, e.lat_deg, 8);
  cell(buffer_, e.lon_deg, 8);
  cell(buffer_, e.heading_deg, 3);
  cell(buffer_, e.heading_sd_deg, 3);
  cell(buffer_, e.pos_sd_m, 2);
  cell(buffer_, e.speed_mps, 3);
  cell(buffer_, e.gyro_bias_dps, 5);
  cell(buffer_, e.mag_off_x, 3);
  cell(buffer_, e.mag_off_y, 3);
  cell(buffer_, e.mag_amp_x, 3);
  cell(buffer_, e.mag_amp_y, 3);
  cell(buffer_, e.odo_scale, 5);
  buffer_.push_back(',');
  buffer_.append(positionSourceName(e.source));
  buffer_.push_back(',');
  if (e.way_id != 0) buffer_.append(std::to_string(e.way_id));
  cell(buffer_, e.match_conf, 3);
  for (const char* text : {status.compass_state, status.compass, status.gps}) {
    buffer_.push_back(',');
    buffer_.append(text);
  }
  buffer_.push_back('\n');
  out_ << buffer_;
}

}  // namespace nav
