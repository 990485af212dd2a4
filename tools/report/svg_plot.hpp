#pragma once
/// @file
/// A small SVG plot writer for the demo report (no dependency beyond the standard library):
/// figures made of panels (axes with ticks, labels and a legend) holding line, point, arrow and
/// horizontal-line series. Every series is one `<g class="series" data-name="...">` group, so
/// the report's tests (and a reader of the file) find each series by name.
///
/// Why our own: the report must build everywhere the project builds, and four series kinds in
/// 2-D axes are a few hundred lines, not a plotting library.
#include <string>
#include <utility>
#include <vector>

namespace ambidex::report {

/// A 2-D point in data coordinates.
struct Point {
  double x = 0.0;
  double y = 0.0;
};

enum class SeriesKind {
  kLine,    ///< a polyline through `points`
  kPoints,  ///< a marker at each of `points`
  kArrows,  ///< an arrow from points[2i] to points[2i + 1]
  kHLine    ///< a horizontal line at points[0].y across the panel
};

struct Series {
  std::string name;  ///< legend text; also the group's data-name
  SeriesKind kind = SeriesKind::kLine;
  std::vector<Point> points;
  std::string color = "#1f77b4";
  bool dashed = false;
  double width = 1.5;  ///< stroke width, or the marker radius for kPoints [px]
};

/// One set of axes.
struct Panel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  /// Same scale on both axes (workspace views), so a path's shape is not distorted.
  bool equal_aspect = false;
  bool legend = true;

  Series& Add(Series s) {
    series.push_back(std::move(s));
    return series.back();
  }
};

/// Panels on a grid, `columns` per row, each `panel_width` x `panel_height` pixels.
struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 1;
  int panel_width = 560;
  int panel_height = 380;
};

/// The SVG document of `figure` (UTF-8 XML with the SVG namespace). Non-finite points are
/// skipped; an empty panel gets the unit range.
std::string RenderSvg(const Figure& figure);

/// Writes RenderSvg(figure) to `path`. @throws Error when the file cannot be written.
void WriteSvg(const Figure& figure, const std::string& path);

/// `text` with the five XML special characters escaped.
std::string XmlEscape(const std::string& text);

/// About `target` round tick values covering [lo, hi] (1, 2 or 5 times a power of ten apart).
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

}  // namespace ambidex::report
