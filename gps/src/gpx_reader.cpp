#include <expat.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

#include "nav/core/csv_line.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/gps/trace.hpp"

namespace nav::gps {
namespace {

struct GpxState {
  GpsTrace* trace = nullptr;
  bool in_point = false;
  bool bad_point = false;
  GpsFix fix;
  std::string text;
  std::string current;  ///< element whose text is collected
  bool saw_gpx = false;
};

const char* localName(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon ? colon + 1 : name;
}

void XMLCALL onStart(void* data, const char* name, const char** attrs) {
  auto& s = *static_cast<GpxState*>(data);
  const char* n = localName(name);
  if (std::strcmp(n, "gpx") == 0) s.saw_gpx = true;
  if (std::strcmp(n, "trkpt") == 0 || std::strcmp(n, "rtept") == 0) {
    s.in_point = true;
    s.bad_point = false;
    s.fix = GpsFix{};
    s.fix.time_s = kNaN;
    bool have_lat = false, have_lon = false;
    for (int i = 0; attrs[i]; i += 2) {
      const auto v = parseFiniteDouble(attrs[i + 1]);
      if (std::strcmp(attrs[i], "lat") == 0) {
        have_lat = v.has_value();
        if (v) s.fix.lat_deg = *v;
      } else if (std::strcmp(attrs[i], "lon") == 0) {
        have_lon = v.has_value();
        if (v) s.fix.lon_deg = *v;
      }
    }
    s.bad_point = !have_lat || !have_lon;
    return;
  }
  if (s.in_point) {
    s.current = n;
    s.text.clear();
  }
}

void XMLCALL onText(void* data, const char* text, int len) {
  auto& s = *static_cast<GpxState*>(data);
  if (s.in_point && !s.current.empty()) s.text.append(text, static_cast<std::size_t>(len));
}

void XMLCALL onEnd(void* data, const char* name) {
  auto& s = *static_cast<GpxState*>(data);
  const char* n = localName(name);
  if (std::strcmp(n, "trkpt") == 0 || std::strcmp(n, "rtept") == 0) {
    s.in_point = false;
    GpsFix probe = s.fix;  // a point without <time> is still a fix
    if (!std::isfinite(probe.time_s)) probe.time_s = 0.0;
    if (s.bad_point || checkGpsFix(probe) != SampleCheck::kOk) {
      ++s.trace->counts.skipped_invalid;
    } else {
      s.trace->fixes.push_back(s.fix);
      s.trace->odometer_step_m.push_back(kNaN);
      s.trace->turn_step_deg.push_back(kNaN);
      ++s.trace->counts.fixes;
    }
    return;
  }
  if (!s.in_point || s.current != n) return;
  if (s.current == "time") {
    s.fix.time_s = parseIsoTime(s.text);
  } else if (auto v = parseFiniteDouble(s.text)) {
    if (s.current == "ele")
      s.fix.alt_m = *v;
    else if (s.current == "hdop")
      s.fix.hdop = *v;
    else if (s.current == "speed")
      s.fix.speed_mps = *v;  // GPX 1.0
    else if (s.current == "course")
      s.fix.course_deg = *v;  // GPX 1.0
  }
  s.current.clear();
}

}  // namespace

GpsTrace readGpx(const std::string& path) {
  LineInput in(path);
  return readGpx(in);
}

GpsTrace readGpx(LineInput& in) {
  GpsTrace trace;
  trace.format = "gpx";
  GpxState state;
  state.trace = &trace;
  // Freed however the read ends (a line reader's InputError too: a NUL byte, a line too long).
  const std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(
      XML_ParserCreateNS(nullptr, ':'), &XML_ParserFree);
  if (!parser) throw std::bad_alloc();
  XML_Parser p = parser.get();
  XML_SetUserData(p, &state);
  XML_SetElementHandler(p, onStart, onEnd);
  XML_SetCharacterDataHandler(p, onText);
  std::string line;
  const std::size_t lines_before = in.lineNumber();  // blank lines a format sniff read
  bool more = true;
  while (more) {
    more = in.getline(line);
    if (more) line.push_back('\n');
    if (XML_Parse(p, line.data(), static_cast<int>(line.size()), !more) == XML_STATUS_ERROR) {
      const std::size_t line_no = lines_before + XML_GetCurrentLineNumber(p);
      const std::string why = XML_ErrorString(XML_GetErrorCode(p));
      throw InputError(in.path(), line_no, "broken XML: " + why);
    }
  }
  if (!state.saw_gpx) throw InputError(in.path(), 0, "not a GPX file (no <gpx> element)");
  return trace;
}

}  // namespace nav::gps
