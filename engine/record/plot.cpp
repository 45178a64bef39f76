#include "engine/record/plot.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/core/error.h"

namespace hapticd::record {

namespace {

// Tableau-10 colours, BGR.
const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
const cv::Scalar kWhite{255, 255, 255}, kBlack{0, 0, 0}, kGrid{225, 225, 225}, kRef{40, 39, 214};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.5, kLabelScale = 0.6, kTitleScale = 0.75;

cv::Scalar colour(std::size_t i) { return kPalette[i % std::size(kPalette)]; }

// Hershey fonts are ASCII only: spell the few non-ASCII symbols we use.
std::string ascii(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xB5) {
      out += 'u';
      ++i;
    }  // µ
    else if (c == 0xCE && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xBC) {
      out += 'u';
      ++i;
    }  // μ
    else if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xB0) {
      out += "deg";
      ++i;
    }  // °
    else if (c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xB7) {
      out += '*';
      ++i;
    }  // ·
    else if (c < 0x80)
      out += static_cast<char>(c);
  }
  return out;
}

cv::Size text_size(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(ascii(s), kFont, scale, thickness, &base);
}

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, const cv::Scalar& c, int thickness = 1) {
  cv::putText(img, ascii(s), org, kFont, scale, c, thickness, cv::LINE_AA);
}

// "nice" tick step (1, 2, 5 × 10^k) giving about `target` ticks over [lo, hi]
double nice_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  char buf[48];
  if (std::abs(v) < step * 1e-6) v = 0.0;
  const double a = std::max(std::abs(v), step);
  if (a >= 1e6 || a < 1e-4) {
    std::snprintf(buf, sizeof buf, "%.2g", v);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

void expand_range(double& lo, double& hi, bool pad) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (hi <= lo) {
    const double d = std::max(1.0, std::abs(lo)) * 0.05;
    lo -= d;
    hi += d;
    return;
  }
  if (pad) {
    const double d = (hi - lo) * 0.05;
    lo -= d;
    hi += d;
  }
}

struct Axes {
  cv::Mat img;
  int left, top, right, bottom;
  double x0, x1, y0, y1;
  bool log_y = false;
  int px(double x) const { return left + static_cast<int>(std::lround((x - x0) / (x1 - x0) * (right - left))); }
  double pyf(double y) const {
    if (log_y) y = std::log10(std::max(y, 1e-300));
    return bottom - (y - y0) / (y1 - y0) * (bottom - top);
  }
  int py(double y) const { return static_cast<int>(std::lround(pyf(y))); }
};

// Frame, grid, ticks, labels, title. y range is in log10 units when log_y.
void draw_axes(Axes& a, const std::string& title, const std::string& subtitle, const std::string& xl,
               const std::string& yl) {
  cv::Mat& img = a.img;
  // x ticks
  const double xs = nice_step(a.x0, a.x1, 8);
  for (double v = std::ceil(a.x0 / xs - 1e-9) * xs; v <= a.x1 + xs * 1e-9; v += xs) {
    const int x = a.px(v);
    cv::line(img, {x, a.top}, {x, a.bottom}, kGrid, 1, cv::LINE_AA);
    cv::line(img, {x, a.bottom}, {x, a.bottom + 6}, kBlack, 1, cv::LINE_AA);
    const std::string s = tick_label(v, xs);
    const cv::Size ts = text_size(s, kTickScale);
    text(img, s, {x - ts.width / 2, a.bottom + 10 + ts.height}, kTickScale, kBlack);
  }
  // y ticks
  int widest = 0;
  if (a.log_y) {
    auto row_of = [&](double e) {
      return static_cast<int>(std::lround(a.bottom - (e - a.y0) / (a.y1 - a.y0) * (a.bottom - a.top)));
    };
    for (int e = static_cast<int>(std::floor(a.y0)); e <= static_cast<int>(std::floor(a.y1)); ++e) {
      for (int k = 2; k <= 9; ++k) {  // minor grid 2..9 × 10^e
        const double le = e + std::log10(static_cast<double>(k));
        if (le <= a.y0 || le >= a.y1) continue;
        const int y = row_of(le);
        cv::line(img, {a.left, y}, {a.right, y}, {242, 242, 242}, 1, cv::LINE_AA);
        cv::line(img, {a.left - 3, y}, {a.left, y}, kBlack, 1, cv::LINE_AA);
      }
    }
    for (int e = static_cast<int>(std::ceil(a.y0 - 1e-9)); e <= static_cast<int>(std::floor(a.y1 + 1e-9)); ++e) {
      const int y = row_of(e);
      cv::line(img, {a.left, y}, {a.right, y}, kGrid, 1, cv::LINE_AA);
      cv::line(img, {a.left - 6, y}, {a.left, y}, kBlack, 1, cv::LINE_AA);
      char buf[24];
      if (e >= -3 && e <= 6)
        std::snprintf(buf, sizeof buf, "%g", std::pow(10.0, e));
      else
        std::snprintf(buf, sizeof buf, "1e%d", e);
      const cv::Size ts = text_size(buf, kTickScale);
      widest = std::max(widest, ts.width);
      text(img, buf, {a.left - 10 - ts.width, y + ts.height / 2}, kTickScale, kBlack);
    }
  } else {
    const double ys = nice_step(a.y0, a.y1, 6);
    for (double v = std::ceil(a.y0 / ys - 1e-9) * ys; v <= a.y1 + ys * 1e-9; v += ys) {
      const int y = a.py(v);
      cv::line(img, {a.left, y}, {a.right, y}, kGrid, 1, cv::LINE_AA);
      cv::line(img, {a.left - 6, y}, {a.left, y}, kBlack, 1, cv::LINE_AA);
      const std::string s = tick_label(v, ys);
      const cv::Size ts = text_size(s, kTickScale);
      widest = std::max(widest, ts.width);
      text(img, s, {a.left - 10 - ts.width, y + ts.height / 2}, kTickScale, kBlack);
    }
  }
  cv::rectangle(img, {a.left, a.top}, {a.right, a.bottom}, kBlack, 1, cv::LINE_AA);

  // title, centred above the plot area
  const cv::Size tt = text_size(title, kTitleScale, 2);
  const int title_y = subtitle.empty() ? a.top - 18 : a.top - 38;
  text(img, title, {(a.left + a.right - tt.width) / 2, title_y}, kTitleScale, kBlack, 2);
  if (!subtitle.empty()) {
    const cv::Size st = text_size(subtitle, kTickScale);
    text(img, subtitle, {(a.left + a.right - st.width) / 2, a.top - 12}, kTickScale, {70, 70, 70});
  }
  // x label, centred below the tick labels
  const cv::Size xt = text_size(xl, kLabelScale);
  text(img, xl, {(a.left + a.right - xt.width) / 2, a.bottom + 58}, kLabelScale, kBlack);
  // y label, rotated, left of the tick labels
  const cv::Size yt = text_size(yl, kLabelScale);
  cv::Mat label(yt.height + 12, yt.width + 4, img.type(), kWhite);
  text(label, yl, {2, yt.height + 4}, kLabelScale, kBlack);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int lx = std::max(2, a.left - 16 - widest - rotated.cols);
  const int ly = std::clamp((a.top + a.bottom - rotated.rows) / 2, 0, img.rows - rotated.rows);
  if (lx + rotated.cols <= img.cols) rotated.copyTo(img(cv::Rect(lx, ly, rotated.cols, rotated.rows)));
}

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  bool dashed;
};

void draw_legend(Axes& a, const std::vector<LegendEntry>& all) {
  if (all.empty()) return;
  const int row = 22, pad = 8, sample = 28;
  // as many entries as fit in the plot area; the rest are summarised in one line
  const int fit = std::max(1, (a.bottom - a.top - 20 - pad * 2) / row);
  std::vector<LegendEntry> entries(
      all.begin(), all.begin() + std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(all.size()), fit));
  if (static_cast<int>(all.size()) > fit) {
    entries.pop_back();
    entries.push_back({"... and " + std::to_string(all.size() - entries.size()) + " more series", kWhite, false});
  }
  int w = 0;
  for (const auto& e : entries) w = std::max(w, text_size(e.label, kTickScale).width);
  const int bw = std::min(pad * 3 + sample + w, a.right - a.left - 20),
            bh = pad * 2 + row * static_cast<int>(entries.size());
  const int x = a.right - bw - 10, y = a.top + 10;
  cv::Mat roi = a.img(cv::Rect(x, y, bw, bh));
  cv::Mat white(roi.size(), roi.type(), kWhite);
  cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);  // translucent box
  cv::rectangle(a.img, {x, y}, {x + bw, y + bh}, {160, 160, 160}, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int cy = y + pad + row * static_cast<int>(i) + row / 2;
    if (entries[i].dashed) {
      for (int sx = 0; sx < sample; sx += 8)
        cv::line(a.img, {x + pad + sx, cy}, {x + pad + std::min(sx + 5, sample), cy}, entries[i].colour, 2,
                 cv::LINE_AA);
    } else {
      cv::line(a.img, {x + pad, cy}, {x + pad + sample, cy}, entries[i].colour, 2, cv::LINE_AA);
    }
    text(a.img, entries[i].label, {x + pad * 2 + sample, cy + 5}, kTickScale, kBlack);
  }
}

void dashed_line(cv::Mat& img, cv::Point p0, cv::Point p1, const cv::Scalar& c) {
  const double len = std::hypot(p1.x - p0.x, p1.y - p0.y);
  const int n = std::max(1, static_cast<int>(len / 12.0));
  for (int i = 0; i < n; ++i) {
    const double t0 = static_cast<double>(i) / n, t1 = t0 + 0.6 / n;
    cv::line(img, {static_cast<int>(p0.x + (p1.x - p0.x) * t0), static_cast<int>(p0.y + (p1.y - p0.y) * t0)},
             {static_cast<int>(p0.x + (p1.x - p0.x) * t1), static_cast<int>(p0.y + (p1.y - p0.y) * t1)}, c, 2,
             cv::LINE_AA);
  }
}

// Polyline of a series; more points than pixels → per-column first/min/max/last (keeps spikes).
std::vector<cv::Point> series_points(const Axes& a, const Series& s) {
  std::vector<cv::Point> pts;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const auto width = static_cast<std::size_t>(a.right - a.left + 1);
  if (n <= width * 3) {
    pts.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts.emplace_back(a.px(s.x[i]), a.py(s.y[i]));
    return pts;
  }
  int col = std::numeric_limits<int>::min();
  int first = 0, lo = 0, hi = 0, last = 0;
  auto flush = [&] {
    if (col == std::numeric_limits<int>::min()) return;
    pts.emplace_back(col, first);
    pts.emplace_back(col, hi);  // pixel rows: smaller is higher
    pts.emplace_back(col, lo);
    pts.emplace_back(col, last);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const int x = a.px(s.x[i]), y = a.py(s.y[i]);
    if (x != col) {
      flush();
      col = x;
      first = lo = hi = last = y;
    } else {
      lo = std::max(lo, y);
      hi = std::min(hi, y);
      last = y;
    }
  }
  flush();
  return pts;
}

Rendered finish(const Axes& a) {
  Rendered r;
  r.left = a.left;
  r.top = a.top;
  r.right = a.right;
  r.bottom = a.bottom;
  r.x_min = a.x0;
  r.x_max = a.x1;
  r.y_min = a.y0;
  r.y_max = a.y1;
  r.image.width = a.img.cols;
  r.image.height = a.img.rows;
  r.image.bgr.assign(a.img.data, a.img.data + a.img.total() * a.img.elemSize());
  return r;
}

Axes make_axes(int width, int height, bool subtitle) {
  Axes a;
  a.img = cv::Mat(height, width, CV_8UC3, kWhite);
  a.left = 110;
  a.top = subtitle ? 70 : 50;
  a.right = width - 30;
  a.bottom = height - 75;
  return a;
}

}  // namespace

int Rendered::px(double x) const {
  return left + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * (right - left)));
}
int Rendered::py(double y) const {
  return bottom - static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * (bottom - top)));
}

Rendered render(const LinePlot& p) {
  Axes a = make_axes(p.width, p.height, !p.subtitle.empty());
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : p.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  for (const RefLine& h : p.hlines) {
    y0 = std::min(y0, h.value);
    y1 = std::max(y1, h.value);
  }
  if (p.y_from_zero) {
    y0 = std::min(y0, 0.0);
    y1 = std::max(y1, 0.0);
  }
  expand_range(x0, x1, false);
  if (p.log_y) {
    // whole decades around the positive values
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const Series& s : p.series)
      for (double v : s.y)
        if (std::isfinite(v) && v > 0.0) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
    for (const RefLine& h : p.hlines)
      if (h.value > 0.0) {
        lo = std::min(lo, h.value);
        hi = std::max(hi, h.value);
      }
    if (!(hi > 0.0)) {
      lo = 1.0;
      hi = 10.0;
    }
    y0 = std::floor(std::log10(lo));
    y1 = std::ceil(std::log10(hi) + 1e-9);
    if (y1 <= y0) y1 = y0 + 1;
    a.log_y = true;
  } else {
    expand_range(y0, y1, true);
    if (p.y_from_zero && y0 < 0.0 && y0 > -(y1 - y0) * 0.06) y0 = 0.0;  // no padding below a zero baseline
  }
  a.x0 = x0;
  a.x1 = x1;
  a.y0 = y0;
  a.y1 = y1;
  draw_axes(a, p.title, p.subtitle, p.x_label, p.y_label + (p.log_y ? " (log scale)" : ""));

  std::vector<LegendEntry> legend;
  cv::Mat clip = a.img(cv::Rect(a.left + 1, a.top + 1, a.right - a.left - 1, a.bottom - a.top - 1));
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    std::vector<cv::Point> pts = series_points(a, p.series[i]);
    for (cv::Point& q : pts) {
      q -= cv::Point(a.left + 1, a.top + 1);
      q.y = std::clamp(q.y, -1, clip.rows);  // log axis: values <= 0 sit on the bottom edge
    }
    if (pts.size() == 1) cv::circle(clip, pts[0], 2, colour(i), cv::FILLED, cv::LINE_AA);
    if (pts.size() >= 2) cv::polylines(clip, pts, false, colour(i), 1, cv::LINE_AA);
    legend.push_back({p.series[i].label, colour(i), false});
  }
  for (const RefLine& h : p.hlines) {
    const int y = a.py(h.value);
    dashed_line(a.img, {a.left, y}, {a.right, y}, kRef);
    legend.push_back({h.label, kRef, true});
  }
  draw_legend(a, legend);
  return finish(a);
}

Rendered render(const Histogram& h) {
  Axes a = make_axes(h.width, h.height, !h.subtitle.empty());
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (const Series& s : h.series)
    for (double v : s.y)
      if (std::isfinite(v)) {
        x0 = std::min(x0, v);
        x1 = std::max(x1, v);
      }
  if (!std::isfinite(x0)) {
    x0 = 0.0;
    x1 = 1.0;
  }
  // a reference line a little beyond the data is pulled into range; far beyond, it is listed off scale
  for (const RefLine& v : h.vlines)
    if (v.value >= x0 - (x1 - x0) && v.value <= x1 + (x1 - x0) * 0.5) {
      x0 = std::min(x0, v.value);
      x1 = std::max(x1, v.value);
    }
  expand_range(x0, x1, true);
  if (x0 < 0.0 && x0 > -(x1 - x0) * 0.06) x0 = 0.0;
  const int nb = std::max(1, h.bins);
  const double bw = (x1 - x0) / nb;
  std::vector<std::vector<double>> counts;
  double cmax = 1.0;
  for (const Series& s : h.series) {
    std::vector<double> c(static_cast<std::size_t>(nb), 0.0);
    for (double v : s.y)
      if (std::isfinite(v)) c[static_cast<std::size_t>(std::clamp(static_cast<int>((v - x0) / bw), 0, nb - 1))] += 1.0;
    for (double n : c) cmax = std::max(cmax, n);
    counts.push_back(std::move(c));
  }
  a.x0 = x0;
  a.x1 = x1;
  a.log_y = h.log_y;
  if (h.log_y) {
    a.y0 = -0.1;
    a.y1 = std::ceil(std::log10(cmax) + 0.05);
  } else {
    a.y0 = 0;
    a.y1 = cmax * 1.08;
  }
  draw_axes(a, h.title, h.subtitle, h.x_label, h.y_label + (h.log_y ? " (log scale)" : ""));

  std::vector<LegendEntry> legend;
  for (std::size_t si = 0; si < counts.size(); ++si) {
    const cv::Scalar c = colour(si);
    const cv::Scalar fill = c * 0.45 + kWhite * 0.55;
    for (int b = 0; b < nb; ++b) {
      const double n = counts[si][static_cast<std::size_t>(b)];
      if (n <= 0) continue;
      const int xa = a.px(x0 + b * bw), xb = std::max(xa + 1, a.px(x0 + (b + 1) * bw));
      const int yt = std::clamp(a.py(n), a.top, a.bottom);
      cv::rectangle(a.img, {xa, yt}, {xb, a.bottom}, fill, cv::FILLED);
      cv::rectangle(a.img, {xa, yt}, {xb, a.bottom}, c, 1);
    }
    legend.push_back({h.series[si].label, c, false});
  }
  for (const RefLine& v : h.vlines) {
    if (v.value < x0 || v.value > x1) {
      legend.push_back({v.label + " (off scale)", kRef, true});
      continue;
    }
    const int x = a.px(v.value);
    dashed_line(a.img, {x, a.top}, {x, a.bottom}, kRef);
    legend.push_back({v.label, kRef, true});
  }
  cv::rectangle(a.img, {a.left, a.top}, {a.right, a.bottom}, kBlack, 1, cv::LINE_AA);
  draw_legend(a, legend);
  return finish(a);
}

void write_png(const Image& img, const std::filesystem::path& path) {
  const cv::Mat m(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.bgr.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), m);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw RuntimeFailure("cannot write " + path.string());
}

Image read_png(const std::filesystem::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_COLOR);
  Image img;
  if (m.empty()) return img;
  img.width = m.cols;
  img.height = m.rows;
  img.bgr.assign(m.data, m.data + m.total() * m.elemSize());
  return img;
}

}  // namespace hapticd::record
