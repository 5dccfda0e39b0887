#pragma once
/// @file nmea_stream.hpp
/// NMEA 0183 as receivers write it, grouped into one fix per epoch.
///
/// A receiver writes several sentences per epoch, in an order of its own (u-blox: RMC, VTG, GGA,
/// GSA, GSV, GLL; others GGA first). The stream groups the sentences that carry the same UTC time
/// field (VTG, GSA and GSV carry none and join the epoch being read) and makes one fix of each
/// epoch: position from GGA, else RMC, else GLL; speed and course from RMC, else VTG; HDOP from
/// GGA, else GSA; the date from the RMC of the epoch, else the nearest RMC before or after it,
/// with the day rolled over at midnight. Without any date the time is seconds since the first
/// epoch's midnight, still increasing across midnight. Talkers GP, GN, GL, GA, GB, BD and GQ are
/// all read. A sentence without a checksum is kept and counted; one with a wrong checksum is
/// skipped and counted; a line that is not NMEA (gpsd JSON of a `gpspipe -r` capture, a comment)
/// is skipped and counted. Nothing here throws: a bad sentence is counted and skipped.

#include <cstddef>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/samples.hpp"

namespace nav::gps {

/// What the stream saw, for the reports of `match`, `inspect` and `live`.
struct NmeaCounts {
  std::size_t sentences = 0;     ///< lines that start with '$'
  std::size_t epochs = 0;        ///< distinct time fields
  std::size_t no_checksum = 0;   ///< sentences without "*hh" (kept)
  std::size_t bad_checksum = 0;  ///< sentences with a wrong checksum (skipped)
  std::size_t not_nmea = 0;      ///< lines skipped that are not NMEA (JSON, comments)
  std::size_t no_fix = 0;        ///< epochs whose sentences say there is no fix
  std::size_t invalid = 0;       ///< epochs with a fix but impossible values
  std::size_t undated = 0;       ///< fixes timed without any RMC date
};

/// Groups NMEA lines into fixes. Feed lines with push(); take fixes with pop(); call finish()
/// at the end of the input so that the last epoch is emitted.
class NmeaStream {
 public:
  /// `hold_undated_epochs`: how many fixes to hold back while no RMC date has been seen (so that
  /// a GGA before the first RMC gets the date of that RMC). A file reader holds them all
  /// (SIZE_MAX); a live reader holds a few and then times the fixes by the time of day.
  explicit NmeaStream(std::size_t hold_undated_epochs);

  /// One line of input, without its line end ('\r' is stripped here).
  void push(std::string_view line);
  /// Ends the input: emits the epoch being read and everything held back.
  void finish();
  /// A live receiver went quiet after a burst: the epoch being read is complete (its fix is
  /// emitted now instead of when the next epoch's first sentence arrives).
  void endOfBurst();
  /// The next complete fix, in input order. False if none is ready.
  bool pop(GpsFix& fix);

  const NmeaCounts& counts() const { return counts_; }

 private:
  struct Epoch {
    double time_of_day_s = kNaN;
    double day_s = kNaN;  ///< midnight of its date, seconds since 1970, from its RMC
    double lat_deg = kNaN, lon_deg = kNaN;
    int position_rank = 0;  ///< 3 GGA, 2 RMC, 1 GLL, 0 none
    double hdop = kNaN, gsa_hdop = kNaN, alt_m = kNaN;
    double speed_mps = kNaN, course_deg = kNaN;
    bool speed_from_rmc = false;
    bool said_no_fix = false;
    bool open = false;
  };

  void sentence(const std::vector<std::string>& f);
  void gga(const std::vector<std::string>& f, Epoch& e);
  void rmc(const std::vector<std::string>& f, Epoch& e);
  void gll(const std::vector<std::string>& f, Epoch& e);
  void zda(const std::vector<std::string>& f, Epoch& e);
  void vtg(const std::vector<std::string>& f, Epoch& e);
  /// The epoch for a sentence with time field `time_text` (starts a new one if it differs).
  Epoch& epochAt(const std::string& time_text);
  void closeEpoch();
  void release(bool all);
  void emit(const Epoch& e, double day_s);

  std::size_t hold_undated_;
  Epoch current_;
  std::string current_time_text_;
  std::deque<Epoch> held_;       ///< closed epochs waiting for a date
  std::deque<GpsFix> ready_;     ///< fixes ready for pop()
  double last_day_s_ = kNaN;     ///< date of the last emitted fix
  double last_tod_s_ = kNaN;     ///< its time of day
  double undated_day_s_ = kNaN;  ///< running midnight when no date is known (0, 86400, ...)
  bool timing_undated_ = false;  ///< fixes already went out without a date: stay on that clock
  NmeaCounts counts_;
  std::vector<std::string> fields_;
  std::string body_;
};

/// True if `line` starts like an NMEA sentence ('$').
inline bool looksLikeNmea(std::string_view line) { return !line.empty() && line[0] == '$'; }

}  // namespace nav::gps
