#include <limits>

#include "nav/core/input_error.hpp"
#include "nav/core/line_input.hpp"
#include "nav/gps/nmea_stream.hpp"
#include "nav/gps/trace.hpp"

namespace nav::gps {

GpsTrace readNmea(LineInput& in) {
  GpsTrace trace;
  trace.format = "nmea";
  // A file is read to its end before any fix is used: hold every undated fix for a date.
  NmeaStream stream(std::numeric_limits<std::size_t>::max());
  std::string line;
  GpsFix fix;
  auto take = [&] {
    while (stream.pop(fix)) {
      trace.fixes.push_back(fix);
      trace.odometer_step_m.push_back(kNaN);
      trace.turn_step_deg.push_back(kNaN);
    }
  };
  while (in.getline(line)) {
    stream.push(line);
    take();
  }
  stream.finish();
  take();
  const NmeaCounts& c = stream.counts();
  if (c.sentences == 0) throw InputError(in.path(), 0, "no NMEA sentence in the file");
  trace.counts.fixes = trace.fixes.size();
  trace.counts.skipped_invalid = c.invalid;
  trace.counts.skipped_checksum = c.bad_checksum;
  trace.counts.skipped_no_fix = c.no_fix;
  trace.nmea = c;
  return trace;
}

GpsTrace readNmea(const std::string& path) {
  LineInput in(path);
  return readNmea(in);
}

}  // namespace nav::gps
