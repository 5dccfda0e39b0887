#include "nav/fusion/fix_consensus.hpp"

#include <algorithm>
#include <cmath>

namespace nav::fusion {
namespace {

/// The median of `n` (at most five) values.
double median5(std::array<double, 5> v, int n) {
  for (int i = 1; i < n; ++i) {  // insertion sort: five values
    for (int j = i; j > 0 && v[static_cast<std::size_t>(j - 1)] > v[static_cast<std::size_t>(j)];
         --j) {
      std::swap(v[static_cast<std::size_t>(j - 1)], v[static_cast<std::size_t>(j)]);
    }
  }
  const auto h = static_cast<std::size_t>(n / 2);
  return n % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

/// The per-axis median of the first `n` offsets (a level a wild fix does not move).
Eigen::Vector2d medianOf(const std::array<Eigen::Vector2d, 5>& v, int n) {
  std::array<double, 5> x{}, y{};
  for (int k = 0; k < n; ++k) {
    x[static_cast<std::size_t>(k)] = v[static_cast<std::size_t>(k)].x();
    y[static_cast<std::size_t>(k)] = v[static_cast<std::size_t>(k)].y();
  }
  return {median5(x, n), median5(y, n)};
}

}  // namespace

Eigen::Vector2d FixConsensus::Segment::tailLevel() const { return medianOf(tail, tail_n); }
Eigen::Vector2d FixConsensus::Segment::headLevel() const { return medianOf(head, head_n); }
Eigen::Vector2d FixConsensus::Segment::tailAt(double time_s) const {
  if (tail_n < 3) return tailLevel();
  // Theil-Sen per axis: the median of the slopes between pairs, the median intercept.
  std::array<double, 10> sx{}, sy{};
  int pairs = 0;
  double first = tail_t[0], last = tail_t[0];
  for (int i = 0; i < tail_n; ++i) {
    first = std::min(first, tail_t[static_cast<std::size_t>(i)]);
    last = std::max(last, tail_t[static_cast<std::size_t>(i)]);
    for (int j = 0; j < tail_n; ++j) {
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      const double dt = tail_t[b] - tail_t[a];
      if (dt <= 0.0 || pairs == 10) continue;
      sx[static_cast<std::size_t>(pairs)] = (tail[b].x() - tail[a].x()) / dt;
      sy[static_cast<std::size_t>(pairs++)] = (tail[b].y() - tail[a].y()) / dt;
    }
  }
  if (pairs < 3) return tailLevel();
  auto median = [](std::array<double, 10> v, int n) {
    std::sort(v.begin(), v.begin() + n);
    return n % 2 == 1 ? v[static_cast<std::size_t>(n / 2)]
                      : 0.5 * (v[static_cast<std::size_t>(n / 2 - 1)] +
                               v[static_cast<std::size_t>(n / 2)]);
  };
  const Eigen::Vector2d slope(median(sx, pairs), median(sy, pairs));
  std::array<double, 10> ix{}, iy{};
  for (int k = 0; k < tail_n; ++k) {
    const auto u = static_cast<std::size_t>(k);
    ix[u] = tail[u].x() - slope.x() * tail_t[u];
    iy[u] = tail[u].y() - slope.y() * tail_t[u];
  }
  const double ahead = std::min(time_s, last + (last - first));  // not beyond its own span
  return Eigen::Vector2d(median(ix, tail_n), median(iy, tail_n)) + slope * ahead;
}

Eigen::Vector2d FixConsensus::Segment::lastOffset() const {
  return tail[static_cast<std::size_t>((tail_at + kLevelFixes - 1) % kLevelFixes)];
}

double FixConsensus::stepM(double white_sd_m, double min_sd_m) const {
  const double root = std::sqrt(2.0 * cfg_.step_chi2);  // a change of two independent errors
  const double low = root * min_sd_m;
  std::size_t n = 0;
  for (std::size_t k = 1; k < fix_count_; ++k) {
    const Fix& a = fixes_[(fix_start_ + k - 1) % kMaxFixes];
    const Fix& b = fixes_[(fix_start_ + k) % kMaxFixes];
    if (!b.step) scratch_[n++] = (b.offset - a.offset).norm();
  }
  if (n < static_cast<std::size_t>(cfg_.min_changes)) return std::max(root * white_sd_m, low);
  auto* q = scratch_.data() + (n * 99) / 100;
  std::nth_element(scratch_.data(), q, scratch_.data() + n);
  return std::max(cfg_.step_quantile_factor * *q, low);
}

void FixConsensus::logSegment(const Segment& s) {
  if (log_) log_->push_back({s.first_s, s.last_s, s.trusted});
}

void FixConsensus::dropOld(double now_s) {
  const double from = now_s - cfg_.window_s;
  while (fix_count_ > 0 && fixes_[fix_start_].time_s < from) {
    fix_start_ = (fix_start_ + 1) % kMaxFixes;
    --fix_count_;
  }
  std::size_t keep = 0;
  // The newest segment stays whatever its age: the next fix is compared with it.
  while (keep + 1 < segment_count_ && segments_[keep].last_s < from) {
    logSegment(segments_[keep++]);
  }
  if (keep > 0) {
    std::copy(segments_.begin() + static_cast<std::ptrdiff_t>(keep),
              segments_.begin() + static_cast<std::ptrdiff_t>(segment_count_), segments_.begin());
    segment_count_ -= keep;
  }
}

double FixConsensus::scoreAt(const Eigen::Vector2d& level, double now_s, double step_m) const {
  const double from = now_s - cfg_.window_s;
  double score = 0.0;
  for (std::size_t i = 0; i < segment_count_; ++i) {
    const Segment& s = segments_[i];
    if ((s.level - level).norm() > step_m) continue;
    const double spacing =
        s.fixes > 1 ? (s.last_s - s.first_s) / static_cast<double>(s.fixes - 1) : 0.0;
    score += std::max(0.0, s.last_s - std::max(s.first_s, from)) + spacing;
  }
  return score;
}

Eigen::Vector2d FixConsensus::bestLevel(double now_s, double step_m) const {
  // Each level's score: the time in the window of every segment at it (within a step). The
  // level trusted before keeps its trust within the margin.
  Eigen::Vector2d best_level = segments_[0].level;
  double best = -1.0;
  for (std::size_t j = 0; j < segment_count_; ++j) {
    const double score = scoreAt(segments_[j].level, now_s, step_m);
    if (score > best) {
      best = score;
      best_level = segments_[j].level;
    }
  }
  if (have_trusted_level_ && best_level != trusted_level_) {
    const double incumbent = scoreAt(trusted_level_, now_s, step_m);
    if (incumbent > 0.0 && best < incumbent + cfg_.switch_margin_s) return trusted_level_;
  }
  return best_level;
}

bool FixConsensus::judgeSegment(Segment& s, const Eigen::Vector2d& best, double step_m) const {
  auto atBest = [&](const Segment& g) { return (g.level - best).norm() <= step_m; };
  if (atBest(s)) return true;
  // Refused when the receiver came back from it (the best level on both sides: an excursion,
  // a jump and its return) and it lies a step away; a level the receiver went to, or came
  // from, and stayed (one side only) only when it lies persist_factor steps away: one-sided
  // changes of a city's receiver are its wander.
  bool before = false, after = false;
  for (std::size_t i = 0; i < segment_count_; ++i) {
    if (!atBest(segments_[i])) continue;
    before = before || segments_[i].last_s < s.first_s;
    after = after || segments_[i].first_s > s.last_s;
  }
  // Once seen with the best level on both sides, an excursion it stays (the fixes before it
  // leave the window; what they showed does not change).
  s.excursion = s.excursion || (before && after);
  const double limit = s.excursion ? step_m : cfg_.persist_factor * step_m;
  return (s.level - best).norm() <= limit;
}

void FixConsensus::vote(double now_s, double step_m) {
  trusted_level_ = bestLevel(now_s, step_m);
  have_trusted_level_ = true;
  for (std::size_t j = 0; j < segment_count_; ++j) {
    Segment& s = segments_[j];
    const bool trusted = judgeSegment(s, trusted_level_, step_m);
    // The newest fix gets its first verdict now; the others are revised if they change.
    const std::size_t judged = j + 1 == segment_count_ ? s.fixes - 1 : s.fixes;
    if (s.trusted != trusted) revised_fixes_ += judged;
    s.trusted = trusted;
  }
}

FixConsensus::Segment& FixConsensus::startSegment(double time_s, const Eigen::Vector2d& offset) {
  if (segment_count_ == kMaxSegments) {
    logSegment(segments_[0]);
    std::copy(segments_.begin() + 1, segments_.end(), segments_.begin());
    --segment_count_;
  }
  Segment s;
  s.id = next_id_++;
  s.first_s = time_s;
  if (segment_count_ > 0) {
    const Segment& prev = segments_[segment_count_ - 1];
    s.from_level = prev.level;
    s.from_tail = prev.tailAt(time_s);
  } else {
    s.from_tail = offset;  // the first segment of the window is level zero
  }
  segments_[segment_count_++] = s;
  return segments_[segment_count_ - 1];
}

void FixConsensus::settleLevel(Segment& s, double step_m) {
  if (segment_count_ == 1) {
    s.level.setZero();  // the first segment of the window is level zero
    return;
  }
  // First the direct evidence: a segment of five fixes or more that its first fixes continue
  // (within the half step that would not have split them from it) gives its level; the
  // dead-reckoned path drifts little over a jump's length, so a return lands on the level the
  // receiver left however its error wandered while away. Then the step from the segment
  // before: within a step, the receiver's wander (its level); beyond, a level of its own.
  const Eigen::Vector2d head = s.headLevel();
  double nearest = cfg_.split_fraction * step_m;
  bool continued = false;
  for (std::size_t j = 0; j + 1 < segment_count_; ++j) {
    const Segment& g = segments_[j];
    if (g.fixes < static_cast<std::size_t>(kLevelFixes)) continue;
    const double d = (head - g.tailLevel()).norm();
    if (d <= nearest) {
      nearest = d;
      s.level = g.level;
      continued = true;
    }
  }
  if (continued) return;
  const Eigen::Vector2d raw = s.from_level + (head - s.from_tail);
  s.level = (raw - s.from_level).norm() <= step_m ? s.from_level : raw;
}

FixConsensus::Verdict FixConsensus::add(double time_s, const Eigen::Vector2d& offset_m,
                                        double white_sd_m, double min_sd_m) {
  if (!cfg_.enabled || !offset_m.allFinite() || !std::isfinite(time_s)) return {};
  dropOld(time_s);
  if (fix_count_ == kMaxFixes) {
    fix_start_ = (fix_start_ + 1) % kMaxFixes;
    --fix_count_;
  }
  Fix& added = fixes_[(fix_start_ + fix_count_++) % kMaxFixes];
  added = {time_s, offset_m, true};  // kept out of the percentile until judged
  const double step_m = stepM(white_sd_m, min_sd_m);
  // A change from the segment's recent level beyond half a step starts a new segment: one fix
  // is too noisy to tell a step, its first five are not (its level is settled from them).
  const bool step =
      segment_count_ == 0 || (offset_m - segments_[segment_count_ - 1].tailAt(time_s)).norm() >
                                 cfg_.split_fraction * step_m;
  added.step = step;
  Segment& s = step ? startSegment(time_s, offset_m) : segments_[segment_count_ - 1];
  s.last_s = time_s;
  if (s.head_n < kLevelFixes) {
    s.head[static_cast<std::size_t>(s.head_n++)] = offset_m;
    settleLevel(s, step_m);
  }
  s.tail[static_cast<std::size_t>(s.tail_at)] = offset_m;
  s.tail_t[static_cast<std::size_t>(s.tail_at)] = time_s;
  s.tail_at = (s.tail_at + 1) % kLevelFixes;
  s.tail_n = std::min(s.tail_n + 1, kLevelFixes);
  ++s.fixes;
  vote(time_s, step_m);

  Verdict v;
  v.trusted = s.trusted;
  v.segment = s.id;
  if (v.trusted) {
    // The last trusted fix's segment, if still in the window, refused now: the position was
    // built on fixes the consensus no longer believes.
    for (std::size_t j = 0; j < segment_count_; ++j) {
      const Segment& g = segments_[j];
      if (g.id == last_trusted_id_ && g.id != s.id && !g.trusted) v.chain_changed = true;
    }
    last_trusted_id_ = s.id;
  } else {
    ++refused_;
  }
  return v;
}

void FixConsensus::reset() {
  for (std::size_t j = 0; j < segment_count_; ++j) logSegment(segments_[j]);
  segment_count_ = 0;
  fix_count_ = 0;
  fix_start_ = 0;
  last_trusted_id_ = 0;
  have_trusted_level_ = false;
}

void FixConsensus::finish() { reset(); }

}  // namespace nav::fusion
