#include "ui/views/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <QFontMetricsF>
#include <QPainter>

namespace fslab::ui {
namespace {

// viridis at t = 0, 0.1, ..., 1 (matplotlib's _viridis_data).
constexpr std::array<std::array<int, 3>, 11> kViridis = {{
    {0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87}, {0x35, 0x5f, 0x8d},
    {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c}, {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70},
    {0x7a, 0xd1, 0x51}, {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25},
}};

}  // namespace

QColor colorFor(double t) {
  if (std::isnan(t)) return {};
  t = std::clamp(t, 0.0, 1.0);
  const double x = t * (kViridis.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), kViridis.size() - 2);
  const double f = x - i;
  int c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<int>(std::lround(kViridis[i][k] + f * (kViridis[i + 1][k] - kViridis[i][k])));
  return QColor(c[0], c[1], c[2]);
}

ColorRange rangeOf(const std::vector<double>& values, double round_to, double min_span) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) return {0.0, std::max(min_span, 0.0)};
  if (hi - lo < min_span) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * min_span;
    hi = mid + 0.5 * min_span;
  }
  if (round_to > 0) {
    lo = std::floor(lo / round_to + 1e-9) * round_to;
    hi = std::ceil(hi / round_to - 1e-9) * round_to;
  }
  return {lo, hi};
}

std::vector<double> niceTicks(double lo, double hi, int max_count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || max_count < 1) return ticks;
  const double raw = (hi - lo) / max_count;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p10;
  for (double m : {1.0, 2.0, 5.0})
    if (m * p10 >= raw) {
      step = m * p10;
      break;
    }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
  return ticks;
}

int tickDecimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 0;
  return std::max(0, static_cast<int>(std::ceil(-std::log10(ticks[1] - ticks[0]) - 1e-9)));
}

void drawAxisTitles(QPainter& p, const QRectF& plot, double x_baseline, const QString& x_title, double y_left,
                    const QString& y_title) {
  const QFontMetricsF fm(p.font());
  p.drawText(QPointF(plot.center().x() - fm.horizontalAdvance(x_title) / 2, x_baseline), x_title);
  p.save();
  p.translate(y_left, plot.center().y());
  p.rotate(-90);
  p.drawText(QPointF(-fm.horizontalAdvance(y_title) / 2, fm.ascent() / 2), y_title);
  p.restore();
}

}  // namespace fslab::ui
