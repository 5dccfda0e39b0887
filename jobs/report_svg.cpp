#include "report_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nav::cli {
namespace {

constexpr double kLeft = 60, kRight = 12, kTop = 24, kBottom = 28;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

/// A tick label: as few digits as the step needs.
std::string label(double v, double step) {
  char buf[32];
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

double niceStep(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= f * mag) return f * mag;
  }
  return 10.0 * mag;
}

}  // namespace

void appendPoints(std::string& out, const std::vector<std::pair<double, double>>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) out += ' ';
    out += num(pts[i].first);
    out += ',';
    out += num(pts[i].second);
  }
}

TimePlot::TimePlot(std::string id, std::string title, std::string unit, double t0, double t1,
                   double width, double height)
    : id_(std::move(id)),
      title_(std::move(title)),
      unit_(std::move(unit)),
      t0_(t0),
      t1_(t1 > t0 ? t1 : t0 + 1.0),
      w_(width),
      h_(height) {}

void TimePlot::setRange(double y_min, double y_max) {
  y0_ = y_min;
  y1_ = y_max > y_min ? y_max : y_min + 1.0;
}

double TimePlot::x(double t) const {
  return kLeft + (t - t0_) / (t1_ - t0_) * (w_ - kLeft - kRight);
}

double TimePlot::y(double v) const {
  const double c = std::clamp(v, y0_, y1_);
  return kTop + (y1_ - c) / (y1_ - y0_) * (h_ - kTop - kBottom);
}

void TimePlot::line(const std::vector<TimeValue>& s, const std::string& cls, double scale) {
  std::vector<std::pair<double, double>> run;
  auto flush = [&] {
    if (run.size() >= 2) {
      body_ += "<polyline class=\"" + cls + "\" points=\"";
      appendPoints(body_, run);
      body_ += "\"/>";
    }
    run.clear();
  };
  for (const TimeValue& p : s) {
    if (!std::isfinite(p.v)) {
      flush();
      continue;
    }
    run.emplace_back(x(p.t), y(p.v * scale));
  }
  flush();
}

void TimePlot::band(const std::vector<TimeValue>& sd, double k, const std::string& cls) {
  std::vector<std::pair<double, double>> upper, lower;
  auto flush = [&] {
    if (upper.size() >= 2) {
      body_ += "<polygon class=\"" + cls + "\" points=\"";
      std::vector<std::pair<double, double>> ring = upper;
      ring.insert(ring.end(), lower.rbegin(), lower.rend());
      appendPoints(body_, ring);
      body_ += "\"/>";
    }
    upper.clear();
    lower.clear();
  };
  for (const TimeValue& p : sd) {
    if (!std::isfinite(p.v)) {
      flush();
      continue;
    }
    upper.emplace_back(x(p.t), y(k * p.v));
    lower.emplace_back(x(p.t), y(-k * p.v));
  }
  flush();
}

void TimePlot::shade(double a, double b, const std::string& cls) {
  shades_ += "<rect class=\"" + cls + "\" x=\"" + num(x(a)) + "\" y=\"" + num(kTop) +
             "\" width=\"" + num(std::max(x(b) - x(a), 1.0)) + "\" height=\"" +
             num(h_ - kTop - kBottom) + "\"/>";
}

std::string TimePlot::svg() const {
  std::string s = "<svg class=\"plot\" id=\"" + id_ + "\" viewBox=\"0 0 " + num(w_) + " " +
                  num(h_) + "\" role=\"img\"><title>" + title_ + "</title>" + shades_;
  // Axes, grid and labels.
  const double ys = niceStep(y1_ - y0_, 5);
  for (double v = std::ceil(y0_ / ys) * ys; v <= y1_ + 1e-9; v += ys) {
    s += "<line class=\"grid\" x1=\"" + num(kLeft) + "\" x2=\"" + num(w_ - kRight) + "\" y1=\"" +
         num(y(v)) + "\" y2=\"" + num(y(v)) + "\"/><text class=\"tick\" x=\"" + num(kLeft - 4) +
         "\" y=\"" + num(y(v) + 4) + "\" text-anchor=\"end\">" + label(v, ys) + "</text>";
  }
  // The time axis counts from the first row (a log's clock may be seconds since 1970).
  const double ts = niceStep(t1_ - t0_, 8);
  for (double r = 0.0; r <= t1_ - t0_ + 1e-9; r += ts) {
    s += "<text class=\"tick\" x=\"" + num(x(t0_ + r)) + "\" y=\"" + num(h_ - 8) +
         "\" text-anchor=\"middle\">" + label(r, ts) + "</text>";
  }
  s += "<text class=\"axis\" x=\"" + num(kLeft) + "\" y=\"14\">" + title_ + " (" + unit_ +
       "), against seconds from the first row (time_s " + label(t0_, 0.01) + ")</text>";
  s += "<rect class=\"frame\" x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" +
       num(w_ - kLeft - kRight) + "\" height=\"" + num(h_ - kTop - kBottom) + "\"/>";
  return s + body_ + "</svg>";
}

std::pair<double, double> robustRange(const std::vector<std::vector<TimeValue>*>& series) {
  std::vector<double> v;
  for (const auto* s : series) {
    for (const TimeValue& p : *s) {
      if (std::isfinite(p.v)) v.push_back(p.v);
    }
  }
  if (v.empty()) return {-1.0, 1.0};
  std::sort(v.begin(), v.end());
  double lo = v[v.size() / 100], hi = v[v.size() - 1 - v.size() / 100];
  if (hi - lo < 1e-9) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double pad = 0.1 * (hi - lo);
  return {lo - pad, hi + pad};
}

double timeX(double t, double t0, double t1, double width) {
  const double span = t1 > t0 ? t1 - t0 : 1.0;
  return kLeft + (t - t0) / span * (width - kLeft - kRight);
}

std::string timeTicks(double t0, double t1, double width, double y) {
  std::string s;
  const double span = t1 > t0 ? t1 - t0 : 1.0;
  const double ts = niceStep(span, 8);
  for (double r = 0.0; r <= span + 1e-9; r += ts) {
    s += "<text class=\"tick\" x=\"" + num(timeX(t0 + r, t0, t1, width)) + "\" y=\"" + num(y) +
         "\" text-anchor=\"middle\">" + label(r, ts) + "</text>";
  }
  return s;
}

}  // namespace nav::cli
