// A small plotter for run figures (OpenCV core/imgproc/imgcodecs, kept inside this module):
// white background, axes with ticks and tick labels, axis labels with units, title, legend,
// several series in distinct colours, anti-aliased lines. Long series are drawn as a per-pixel
// min/max envelope, so spikes (deadline misses) stay visible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hapticd::record {

struct Series {
  std::string label;
  std::vector<double> x, y;
};

struct RefLine {  // a horizontal (line plot) or vertical (histogram) reference line, dashed
  std::string label;
  double value = 0.0;
};

struct LinePlot {
  std::string title;
  std::string subtitle;  // one smaller line under the title (e.g. summary figures)
  std::string x_label;   // with unit: "time (s)"
  std::string y_label;   // with unit: "tick duration (µs)"
  std::vector<Series> series;
  std::vector<RefLine> hlines;
  bool y_from_zero = false;  // include 0 in the y range
  bool log_y = false;        // log10 y axis (values <= 0 are drawn at the bottom)
  int width = 1280, height = 640;
};

struct Histogram {
  std::string title;
  std::string subtitle;
  std::string x_label;
  std::string y_label = "ticks";
  std::vector<Series> series;   // only y is used: the values to bin
  std::vector<RefLine> vlines;  // drawn when inside the data range; else listed as off scale
  int bins = 80;
  bool log_y = true;  // counts on a log scale (long tails stay visible)
  int width = 1280, height = 640;
};

// 8-bit BGR pixels, row-major.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgr;
  const std::uint8_t* at(int x, int y) const {
    return &bgr[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
  }
};

// Where the data went: the plot area in pixels and the axis ranges (for tests and overlays).
struct Rendered {
  Image image;
  int left = 0, top = 0, right = 0, bottom = 0;  // plot area, pixels
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int px(double x) const;  // data → pixel column
  int py(double y) const;  // data → pixel row (linear axes)
};

Rendered render(const LinePlot& p);
Rendered render(const Histogram& h);
// Writes a PNG; throws RuntimeFailure when it cannot.
void write_png(const Image& img, const std::filesystem::path& path);
Image read_png(const std::filesystem::path& path);  // empty Image when unreadable

}  // namespace hapticd::record
