// libFuzzer: the C ABI (navigator/navigator.h) as an embedding program drives it. The input is
// decoded into a sequence of up to 1,000 calls: pushes of every kind with times and values that go
// forward, backward, jump, or are NaN, inf, 1e300, zero; fixes of any content; start, declination,
// state saved and restored (its own file, or the input's bytes as a state), NULL arguments. Every
// call must return a status; the estimate must stay on the globe and its figures finite or NaN as
// documented; a state the engine saved must restore.
#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "navigator/navigator.h"

namespace {

/// Reads the input front to back; past its end every read gives 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool more() const { return i_ < n_; }
  std::uint8_t byte() { return i_ < n_ ? d_[i_++] : 0; }
  /// A value: one of the hostile ones, a small number, or the raw bits of a double.
  double value() {
    static const double kHostile[] = {0.0,    -0.0,  NAN,    INFINITY, -INFINITY, 1e300,
                                      -1e300, 1e200, 1e-300, 1.7e12,   -1.0,      90.0,
                                      180.0,  360.0, 1e6,    4e9};
    const std::uint8_t k = byte();
    if (k < 64) return kHostile[k % 16];
    if (k < 192) return (static_cast<double>(byte()) - 128.0) / 4.0;
    double v = 0.0;
    std::uint8_t raw[8];
    for (std::uint8_t& b : raw) b = byte();
    std::memcpy(&v, raw, sizeof(v));
    return v;
  }
  /// A time: mostly a little after the last one, sometimes anything.
  double time(double& last) {
    const std::uint8_t k = byte();
    if (k < 200) return last += k / 100.0;
    return last = value();
  }
  std::string rest(std::size_t at_most) {
    const std::size_t n = std::min(at_most, n_ - i_);
    std::string s(reinterpret_cast<const char*>(d_ + i_), n);
    i_ += n;
    return s;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
};

bool onGlobeOrNaN(double lat, double lon) {
  if (std::isnan(lat) || std::isnan(lon)) return std::isnan(lat) && std::isnan(lon);
  return std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0;
}

void checkEstimate(nav_engine* h) {
  nav_estimate e;
  if (nav_get_estimate(h, &e) != NAV_OK) std::abort();
  if (!onGlobeOrNaN(e.lat_deg, e.lon_deg)) std::abort();
  if (std::isfinite(e.heading_deg) && !(e.heading_deg >= 0.0 && e.heading_deg < 360.0))
    std::abort();
  if (std::isinf(e.pos_sd_m) || std::isinf(e.heading_sd_deg) || e.pos_sd_m < 0.0) std::abort();
}

const std::string& path(const char* what) {
  static const std::string base = "/tmp/nav_fuzz_capi_" + std::to_string(::getpid());
  static std::string p;
  p = base + what;
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  nav_engine* h = nav_engine_create(nullptr, nullptr);
  if (!h) std::abort();  // the defaults always make an engine
  double t = 0.0;
  int reverse = 0;
  int saves = 0;  // each a file written and an engine made: a few per input keep it fast
  for (int op = 0; in.more() && op < 1000; ++op) {
    switch (in.byte() % 14) {
      case 0:
      case 1:
      case 2:
        nav_push_gyro(h, in.time(t), in.value());
        break;
      case 3:
        nav_push_compass(h, in.time(t), in.value(), in.value());
        break;
      case 4:
        nav_push_speed(h, in.time(t), in.value(), reverse = in.byte() & 1);
        break;
      case 5:
        nav_push_odometer(h, in.time(t), in.value(), reverse);
        break;
      case 6: {
        nav_gps_fix f;
        if (in.byte() & 1) {
          nav_gps_fix_init(&f);
        } else {
          f = nav_gps_fix{};
        }
        f.time_s = in.time(t);
        f.lat_deg = in.value();
        f.lon_deg = in.value();
        f.acc_m = in.value();
        if (in.byte() & 1) f.speed_mps = in.value();
        if (in.byte() & 1) f.course_deg = in.value();
        if (in.byte() & 1) f.hdop = in.value();
        nav_push_gps(h, &f);
        break;
      }
      case 7:
        checkEstimate(h);
        break;
      case 8:
        nav_set_start(h, in.value(), in.value(), in.value());
        break;
      case 9:
        nav_set_declination(h, in.value());
        break;
      case 10: {
        if (++saves > 4) break;
        const std::string p = path(".state");
        if (nav_save_state(h, p.c_str()) == NAV_OK) {
          nav_engine* b = nav_engine_create(nullptr, nullptr);
          if (nav_restore_state(b, p.c_str()) != NAV_OK) {  // a state it saved must restore
            std::fprintf(stderr, "saved state refused: %s\n", nav_last_error(b));
            std::abort();
          }
          checkEstimate(b);
          nav_engine_destroy(b);
        }
        break;
      }
      case 11: {
        if (++saves > 4) break;
        const std::string p = path(".bytes.state");
        std::ofstream(p, std::ios::binary) << in.rest(in.byte() * 4u);
        nav_restore_state(h, p.c_str());
        break;
      }
      case 12:
        nav_push_gps(h, nullptr);
        nav_get_estimate(h, nullptr);
        nav_save_state(h, nullptr);
        nav_restore_state(h, nullptr);
        break;
      default:
        (void)nav_last_error(h);
        break;
    }
  }
  checkEstimate(h);
  nav_engine_destroy(h);
  return 0;
}
