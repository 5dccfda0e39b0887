// navigator live: the engine on live input. GPS from gpsd (JSON over its socket) or an NMEA
// stream, the car's sensors as drive-log rows from a stream, the track written row by row as it
// comes, the matched route at the end. SIGINT / SIGTERM end it normally (exit 0).
#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "live_session.hpp"
#include "live_sources.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/output_file.hpp"
#include "nav/fusion/config_file.hpp"

namespace nav::cli {
namespace {

constexpr const char* kHelp =
    "Usage: navigator live (--gpsd HOST:PORT | --nmea PATH | --sensors PATH) [OPTIONS]\n"
    "\n"
    "Runs the engine on live input and writes the track as it comes, one TRACK.csv row per\n"
    "gyro sample of --sensors, or, with no gyro in the input, one row per GPS fix; each row is\n"
    "flushed when written. GPS comes from gpsd (--gpsd: its JSON reports, TPV and SKY) or from\n"
    "an NMEA stream (--nmea: a tty, pty, FIFO, file or - for standard input; sentences grouped\n"
    "by epoch). --sensors reads the car's sensors as drive-log rows (docs/INTERFACES.md) from a\n"
    "stream; their time_s must be on the GPS clock (seconds since 1970, UTC) when both are\n"
    "given. Without speed or odometer the GPS speed (or the fixes' motion) moves the car.\n"
    "The input's end (gpsd closing, the stream's end of file) or SIGINT / SIGTERM ends the run\n"
    "normally: exit 0, every row written so far kept, the route (--route-out) written, a\n"
    "summary printed to standard error. Outputs are written in place, as they grow.\n"
    "\n";

void readSources(const Args& args, LiveOptions& o) {
  o.gpsd = args.value("gpsd");
  o.nmea = args.value("nmea");
  o.sensors = args.value("sensors");
  if (o.gpsd && o.nmea) throw UsageError("give --gpsd or --nmea, not both");
  if (!o.gpsd && !o.nmea && !o.sensors) {
    throw UsageError("live needs --gpsd, --nmea or --sensors (see navigator live --help)");
  }
  o.map_path = args.value("map");
  o.route_out = args.value("route-out");
  o.nmea_out = args.value("nmea-out");
  if (o.route_out && !o.map_path) throw UsageError("--route-out needs --map");
  o.out_path = args.value("out").value_or("-");
}

void readEngineSettings(const Args& args, LiveOptions& o) {
  o.config_path = args.value("config");
  if (o.config_path) {
    fusion::ConfigFileSettings s;
    fusion::readConfigFile(*o.config_path, o.engine, s, [](const std::string& m) {
      std::cerr << "navigator live: warning: " << m << '\n';
    });
    o.declination_deg = s.declination_deg;
    o.date = s.date;
    o.compass_axes = s.compass_axes;
  }
  if (auto d = args.number("declination-deg")) o.declination_deg = d;
  if (auto d = args.value("date")) o.date = d;
  if (auto s = args.value("start")) {
    double lat = 0, lon = 0, h = kNaN;
    const int n = std::sscanf(s->c_str(), "%lf,%lf,%lf", &lat, &lon, &h);
    if (n < 2 || std::abs(lat) > 90.0 || std::abs(lon) > 180.0) {
      throw UsageError("option --start: '" + *s + "' is not LAT,LON[,HEADING]");
    }
    o.start = LatLon{lat, lon};
    if (n == 3) o.start_heading_deg = h;
  }
}

void readTiming(const Args& args, LiveOptions& o) {
  if (auto ms = args.number("idle-ms")) {
    if (!(*ms > 0.0 && *ms <= 10000.0)) throw UsageError("option --idle-ms must be in (0, 10000]");
    o.idle_ms = *ms;
  }
  if (auto w = args.number("gpsd-wait-s")) {
    if (!(*w >= 0.0 && *w <= 3600.0)) throw UsageError("option --gpsd-wait-s must be in [0, 3600]");
    o.gpsd_wait_s = *w;
  }
  o.quiet = args.has("quiet");
}

LiveOptions readOptions(const Args& args) {
  LiveOptions o;
  readSources(args, o);
  readEngineSettings(args, o);
  readTiming(args, o);
  return o;
}

/// Polls the sources until both have ended or a signal came.
class LiveLoop {
 public:
  /// `reconnect`, when set, is asked for a new source when the GPS source ends (gpsd went
  /// away); it throws InputError when it gives up.
  LiveLoop(LiveSession& session, std::unique_ptr<GpsSource>& gps, SensorThread* sensors,
           double idle_ms, std::function<std::unique_ptr<GpsSource>()> reconnect)
      : session_(session),
        gps_owner_(gps),
        gps_(gps.get()),
        reconnect_(std::move(reconnect)),
        sensors_(sensors),
        idle_ms_(idle_ms),
        gps_open_(gps != nullptr),
        sensors_open_(sensors != nullptr) {}

  /// True if a signal ended it.
  bool run() {
    while (gps_open_ || sensors_open_) {
      if (interrupted()) return true;
      pollOnce();
    }
    for (const GpsFix& f : held_) session_.onFix(f, readAt(std::chrono::steady_clock::now()));
    return false;
  }

 private:
  /// When a fix was read, for its latency: none for a file read as fast as it can be.
  std::optional<std::chrono::steady_clock::time_point> readAt(
      std::chrono::steady_clock::time_point t) const {
    if (gps_ && gps_->realTime()) return t;
    return std::nullopt;
  }

  void pollOnce() {
    pollfd fds[2];
    nfds_t n = 0;
    if (gps_open_) fds[n++] = {gps_->fd(), POLLIN, 0};
    if (sensors_open_) fds[n++] = {sensors_->wakeFd(), POLLIN, 0};
    const int ready = ::poll(fds, n, static_cast<int>(idle_ms_));
    if (ready < 0) return;  // EINTR: the signal is looked at by run()
    fixes_.clear();
    const auto read_at = std::chrono::steady_clock::now();
    constexpr short kReadable = POLLIN | POLLHUP | POLLERR;
    if (ready == 0) {
      if (gps_open_) gps_->idle(fixes_);
    } else {
      nfds_t i = 0;
      if (gps_open_ && (fds[i++].revents & kReadable)) readGps();
      if (sensors_open_ && (fds[i].revents & kReadable)) takeSensorRows();
    }
    // Until the sensors' header says whether there is a gyro, fixes wait (a few at most).
    if (sensors_open_ && !gyro_known_) {
      held_.insert(held_.end(), fixes_.begin(), fixes_.end());
      return;
    }
    for (const GpsFix& f : held_) session_.onFix(f, readAt(read_at));
    held_.clear();
    for (const GpsFix& f : fixes_) session_.onFix(f, readAt(read_at));
  }

  void readGps() {
    gps_open_ = gps_->readFixes(fixes_);
    if (!gps_open_ && reconnect_) reconnectGps();
  }

  void takeSensorRows() {
    rows_.clear();
    sensors_open_ = sensors_->take(rows_);
    if (!gyro_known_ && (!rows_.empty() || !sensors_open_)) {
      gyro_known_ = true;
      session_.setGyroInput(sensors_->hasGyro());
    }
    for (const DriveLogRow& r : rows_) session_.onSensorRow(r);
  }

  /// The source ended: a new connection (as at start), or the reason it could not be had.
  void reconnectGps() {
    std::fprintf(stderr, "navigator live: %s closed: connecting again\n", gps_->describe().c_str());
    try {
      GpsSourceCounts before = gps_->carried;
      before += gps_->counts();
      gps_owner_ = reconnect_();
      gps_owner_->carried = before;
      gps_ = gps_owner_.get();
      gps_open_ = true;
    } catch (const InputError& e) {
      lost_ = e.what();
    }
  }

 public:
  /// Why the GPS source was lost for good (empty: it was not).
  const std::string& lost() const { return lost_; }

 private:
  LiveSession& session_;
  std::unique_ptr<GpsSource>& gps_owner_;
  GpsSource* gps_;
  std::function<std::unique_ptr<GpsSource>()> reconnect_;
  std::string lost_;
  SensorThread* sensors_;
  double idle_ms_;
  bool gps_open_, sensors_open_, gyro_known_ = false;
  std::vector<GpsFix> fixes_, held_;
  std::vector<DriveLogRow> rows_;
};

}  // namespace

int runLive(const Argv& argv) {
  Args args("live",
            {{"gpsd", "HOST:PORT", "read gpsd's JSON reports (port 2947 if not given)"},
             {"nmea", "PATH", "read an NMEA stream: tty, pty, FIFO, file, or - for stdin"},
             {"sensors", "PATH", "the car's sensors as drive-log rows (stream, or -)"},
             {"map", "MAP.gpkg", "road map: online matching and feedback"},
             {"config", "FILE", "sensor conventions and filter settings (as run --config)"},
             {"out", "TRACK.csv", "track output, flushed per row (default -: standard output)"},
             {"route-out", "ROUTE.csv", "matched route, written at the end (needs --map)"},
             {"nmea-out", "PATH", "the estimate as NMEA RMC + GGA per track row (or -)"},
             {"start", "LAT,LON[,HEADING]", "initial position (and heading) before any fix"},
             {"declination-deg", "D", "magnetic declination (default: World Magnetic Model)"},
             {"date", "YYYY-MM-DD", "date for the magnetic model (default today)"},
             {"gpsd-wait-s", "S", "try a refused gpsd connection again for S s (default 10)"},
             {"idle-ms", "MS", "an NMEA epoch closes after MS of silence (default 50)"},
             {"quiet", "", "no summary"}},
            argv);
  if (args.helpRequested()) {
    std::cout << kHelp << args.optionsHelp();
    return 0;
  }
  const LiveOptions opt = readOptions(args);
  // No output over an input or another output (the same check as run's and match's): live
  // truncates its outputs as it starts.
  std::vector<std::string> inputs, outputs{opt.out_path};
  for (const auto* i : {&opt.sensors, &opt.nmea, &opt.map_path, &opt.config_path}) {
    if (*i && !isStdStream(**i)) inputs.push_back(**i);
  }
  for (const auto* o : {&opt.route_out, &opt.nmea_out}) {
    if (*o) outputs.push_back(**o);
  }
  refuseOutputOverInput(inputs, outputs);
  std::unique_ptr<GpsSource> gps;
  if (opt.gpsd) gps = connectGpsd(*opt.gpsd, opt.gpsd_wait_s);
  if (opt.nmea) gps = openNmeaStream(*opt.nmea);
  std::unique_ptr<SensorThread> sensors;
  if (opt.sensors) sensors = std::make_unique<SensorThread>(*opt.sensors);
  LiveSession session(opt);
  std::function<std::unique_ptr<GpsSource>()> reconnect;
  if (opt.gpsd) reconnect = [&] { return connectGpsd(*opt.gpsd, opt.gpsd_wait_s); };
  LiveLoop loop(session, gps, sensors.get(), opt.idle_ms, reconnect);
  const bool by_signal = loop.run();
  session.finish(gps.get(), by_signal, opt.quiet);
  if (!loop.lost().empty()) {
    // The rows and the route are kept; a supervisor sees the source was lost.
    std::cerr << "navigator live: the GPS source is gone: " << loop.lost() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace nav::cli
