// The one colour map of fslab's height displays (heat map, profile legend swatches, the 3D
// surface): viridis (matplotlib; perceptually uniform, readable in greyscale and by most
// colour-blind viewers), linear interpolation between 11 samples of the published table.
// t = 0 is low (dark blue-violet), t = 1 high (yellow). With it, the range and axis
// helpers the height plots share (colour bar scale, ticks, axis titles).
#pragma once

#include <QColor>
#include <QRectF>
#include <QString>
#include <vector>

class QPainter;

namespace fslab::ui {

// t clamped to [0, 1]; NaN gives an invalid QColor.
QColor colorFor(double t);

// A value range mapped onto [0, 1] (heights in metres on the fslab displays).
struct ColorRange {
  double lo = 0, hi = 1;
  double normalized(double value) const { return hi > lo ? (value - lo) / (hi - lo) : 0.5; }
  QColor colorOf(double value) const { return colorFor(normalized(value)); }
};

// The finite values' range, widened to whole `round_to` steps outward (0: exact), and
// to at least `min_span` around its middle so a flat floor is not stretched over the
// whole map. Empty or all-NaN input gives [0, min_span].
ColorRange rangeOf(const std::vector<double>& values, double round_to = 0.0, double min_span = 0.0);

// Round tick values (1, 2 or 5 x 10^k apart) inside [lo, hi], at most about max_count of
// them: the axes of the plots and the colour bar's scale.
std::vector<double> niceTicks(double lo, double hi, int max_count);
// The decimals that tell such ticks apart (0.05 apart: 2).
int tickDecimals(const std::vector<double>& ticks);

// The axis titles of a plot area: `x_title` centred below it with its baseline at
// `x_baseline`, `y_title` turned upright along its left side, centred at `y_left` px from
// the widget's edge. Current pen and font.
void drawAxisTitles(QPainter& p, const QRectF& plot, double x_baseline, const QString& x_title, double y_left,
                    const QString& y_title);

}  // namespace fslab::ui
