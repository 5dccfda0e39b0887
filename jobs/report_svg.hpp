#pragma once
// Inline SVG for navigator report: a time plot with axes, and the few path helpers the map and
// the compass plot share. Coordinates are written with one decimal: the page stays small.
#include <string>
#include <utility>
#include <vector>

#include "report_model.hpp"

namespace nav::cli {

/// Appends "x,y x,y ..." of `pts` to `out`.
void appendPoints(std::string& out, const std::vector<std::pair<double, double>>& pts);

/// A plot of values against time, `width` x `height` pixels with margins for the labels.
class TimePlot {
 public:
  TimePlot(std::string id, std::string title, std::string unit, double t0, double t1,
           double width = 960, double height = 240);
  /// The y range; symmetric: [-y, y].
  void setRange(double y_min, double y_max);
  /// A line through the series (NaN splits it), CSS class `cls`.
  void line(const std::vector<TimeValue>& s, const std::string& cls, double scale = 1.0);
  /// A band between -k*sd and +k*sd (NaN splits it), CSS class `cls`.
  void band(const std::vector<TimeValue>& sd, double k, const std::string& cls);
  /// Shades [a, b) of the time axis.
  void shade(double a, double b, const std::string& cls);
  /// The whole <svg> element.
  std::string svg() const;

 private:
  double x(double t) const;
  double y(double v) const;
  std::string id_, title_, unit_, body_, shades_;
  double t0_, t1_, w_, h_, y0_ = -1.0, y1_ = 1.0;
};

/// Where time `t` lies on the x axis of a TimePlot of `width` over [t0, t1] (the same margins).
double timeX(double t, double t0, double t1, double width);
/// A TimePlot's time labels (seconds from t0) at height `y`, for a strip drawn beside plots.
std::string timeTicks(double t0, double t1, double width, double y);

/// A range that holds most of the values: [min, max] of the finite values with their 1st and
/// 99th percentiles, widened 10 %; (-1, 1) without values.
std::pair<double, double> robustRange(const std::vector<std::vector<TimeValue>*>& series);

}  // namespace nav::cli
