#include "tools/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::report {

namespace {

constexpr double kMarginLeft = 64;
constexpr double kMarginRight = 16;
constexpr double kMarginTop = 30;
constexpr double kMarginBottom = 44;
constexpr double kFigureTitle = 30;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  /// Pads by 5 % each side; a single value gets +-0.5 (or +-5 % of it).
  void Pad() {
    if (empty()) {
      lo = 0.0;
      hi = 1.0;
      return;
    }
    double span = hi - lo;
    if (span <= 1e-12) span = std::max(std::abs(lo) * 0.1, 1e-3);
    lo -= 0.05 * span;
    hi += 0.05 * span;
  }
  double span() const { return hi - lo; }
};

std::string Num(double v) {
  return fmt::format("{:.2f}", v);
}

std::string TickLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", v, std::clamp(decimals, 0, 6));
}

bool Finite(const Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// Maps data to pixels inside one panel's plot area.
struct Mapper {
  double x0, y0, w, h;  // plot area in pixels
  Range xr, yr;
  double X(double x) const { return x0 + (x - xr.lo) / xr.span() * w; }
  double Y(double y) const { return y0 + h - (y - yr.lo) / yr.span() * h; }
};

void RenderPanel(const Panel& panel, double ox, double oy, double width, double height, int index,
                 std::string& out) {
  Range xr, yr;
  bool has_hline = false;
  for (const Series& s : panel.series) {
    for (const Point& p : s.points) {
      if (s.kind == SeriesKind::kHLine) {
        yr.Add(p.y);
        has_hline = true;
      } else if (Finite(p)) {
        xr.Add(p.x);
        yr.Add(p.y);
      }
    }
  }
  (void)has_hline;
  xr.Pad();
  yr.Pad();
  Mapper m{ox + kMarginLeft,
           oy + kMarginTop,
           width - kMarginLeft - kMarginRight,
           height - kMarginTop - kMarginBottom,
           xr,
           yr};
  if (panel.equal_aspect) {
    // Widen the range of the axis with fewer metres per pixel.
    const double sx = xr.span() / m.w;
    const double sy = yr.span() / m.h;
    if (sx > sy) {
      const double c = 0.5 * (m.yr.lo + m.yr.hi);
      m.yr.lo = c - 0.5 * sx * m.h;
      m.yr.hi = c + 0.5 * sx * m.h;
    } else {
      const double c = 0.5 * (m.xr.lo + m.xr.hi);
      m.xr.lo = c - 0.5 * sy * m.w;
      m.xr.hi = c + 0.5 * sy * m.w;
    }
  }
  const std::string clip = fmt::format("clip{}", index);
  out += fmt::format("<g class=\"panel\" data-title=\"{}\">\n", XmlEscape(panel.title));
  out += fmt::format(
      "<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>"
      "</defs>\n",
      clip, Num(m.x0), Num(m.y0), Num(m.w), Num(m.h));
  out += fmt::format(
      "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" "
      "stroke=\"#444\" stroke-width=\"1\"/>\n",
      Num(m.x0), Num(m.y0), Num(m.w), Num(m.h));
  // Ticks and grid.
  const auto xt = NiceTicks(m.xr.lo, m.xr.hi);
  const auto yt = NiceTicks(m.yr.lo, m.yr.hi);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  out += "<g class=\"ticks\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#333\">\n";
  for (double t : xt) {
    const double x = m.X(t);
    out += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\" stroke-width=\"0.5\"/>"
        "<text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
        Num(x), Num(m.y0), Num(m.y0 + m.h), Num(m.y0 + m.h + 14), TickLabel(t, xstep));
  }
  for (double t : yt) {
    const double y = m.Y(t);
    out += fmt::format(
        "<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\" stroke=\"#ddd\" stroke-width=\"0.5\"/>"
        "<text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{5}</text>\n",
        Num(y), Num(m.x0), Num(m.x0 + m.w), Num(m.x0 - 4), Num(y + 4), TickLabel(t, ystep));
  }
  out += "</g>\n";
  out += fmt::format(
      "<text class=\"title\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-family=\"sans-serif\" "
      "font-size=\"13\" font-weight=\"bold\">{}</text>\n",
      Num(m.x0 + 0.5 * m.w), Num(oy + 18), XmlEscape(panel.title));
  out += fmt::format(
      "<text class=\"xlabel\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-family=\"sans-serif\" "
      "font-size=\"12\">{}</text>\n",
      Num(m.x0 + 0.5 * m.w), Num(oy + height - 8), XmlEscape(panel.x_label));
  out += fmt::format(
      "<text class=\"ylabel\" x=\"{0}\" y=\"{1}\" text-anchor=\"middle\" font-family=\"sans-serif\""
      " font-size=\"12\" transform=\"rotate(-90 {0} {1})\">{2}</text>\n",
      Num(ox + 14), Num(m.y0 + 0.5 * m.h), XmlEscape(panel.y_label));

  // Series, clipped to the plot area.
  for (const Series& s : panel.series) {
    const std::string dash = s.dashed ? " stroke-dasharray=\"6 4\"" : "";
    out += fmt::format(
        "<g class=\"series\" data-name=\"{}\" data-kind=\"{}\" clip-path=\"url(#{})\">\n",
        XmlEscape(s.name),
        s.kind == SeriesKind::kLine     ? "line"
        : s.kind == SeriesKind::kPoints ? "points"
        : s.kind == SeriesKind::kArrows ? "arrows"
                                        : "hline",
        clip);
    switch (s.kind) {
      case SeriesKind::kLine: {
        std::string pts;
        for (const Point& p : s.points) {
          if (!Finite(p)) continue;
          pts += fmt::format("{},{} ", Num(m.X(p.x)), Num(m.Y(p.y)));
        }
        if (!pts.empty()) pts.pop_back();
        out += fmt::format(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n", pts,
            s.color, Num(s.width), dash);
        break;
      }
      case SeriesKind::kPoints:
        for (const Point& p : s.points) {
          if (!Finite(p)) continue;
          out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"/>\n", Num(m.X(p.x)),
                             Num(m.Y(p.y)), Num(s.width), s.color);
        }
        break;
      case SeriesKind::kArrows:
        for (std::size_t i = 0; i + 1 < s.points.size(); i += 2) {
          const Point& a = s.points[i];
          const Point& b = s.points[i + 1];
          if (!Finite(a) || !Finite(b)) continue;
          const double x1 = m.X(a.x), y1 = m.Y(a.y), x2 = m.X(b.x), y2 = m.Y(b.y);
          out += fmt::format(
              "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>",
              Num(x1), Num(y1), Num(x2), Num(y2), s.color, Num(s.width));
          const double len = std::hypot(x2 - x1, y2 - y1);
          if (len > 1e-6) {  // head: two short strokes at +-25 degrees
            const double ux = (x2 - x1) / len, uy = (y2 - y1) / len;
            const double hl = std::min(6.0, 0.5 * len);
            for (double sgn : {1.0, -1.0}) {
              const double c = std::cos(0.45), sn = sgn * std::sin(0.45);
              const double hx = x2 - hl * (c * ux - sn * uy);
              const double hy = y2 - hl * (sn * ux + c * uy);
              out += fmt::format(
                  "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" "
                  "stroke-width=\"{}\"/>",
                  Num(x2), Num(y2), Num(hx), Num(hy), s.color, Num(s.width));
            }
          }
          out += "\n";
        }
        break;
      case SeriesKind::kHLine:
        for (const Point& p : s.points) {
          if (!std::isfinite(p.y)) continue;
          out += fmt::format(
              "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" "
              "stroke-width=\"{}\"{}/>\n",
              Num(m.x0), Num(m.Y(p.y)), Num(m.x0 + m.w), Num(m.Y(p.y)), s.color, Num(s.width),
              dash);
        }
        break;
    }
    out += "</g>\n";
  }

  // Legend (top right, inside the plot area).
  if (panel.legend && !panel.series.empty()) {
    std::vector<const Series*> shown;
    for (const Series& s : panel.series) {
      bool dup = false;
      for (const Series* o : shown)
        dup = dup || o->name == s.name;
      if (!dup && !s.name.empty()) shown.push_back(&s);
    }
    std::size_t longest = 0;
    for (const Series* s : shown)
      longest = std::max(longest, s->name.size());
    const double lw = 34 + 6.2 * static_cast<double>(longest);
    const double lh = 6 + 16 * static_cast<double>(shown.size());
    const double lx = m.x0 + m.w - lw - 6;
    const double ly = m.y0 + 6;
    out += fmt::format(
        "<g class=\"legend\" font-family=\"sans-serif\" font-size=\"11\"><rect x=\"{}\" y=\"{}\" "
        "width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n",
        Num(lx), Num(ly), Num(lw), Num(lh));
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const Series& s = *shown[i];
      const double y = ly + 14 + 16 * static_cast<double>(i);
      if (s.kind == SeriesKind::kPoints) {
        out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", Num(lx + 14),
                           Num(y - 4), s.color);
      } else {
        out += fmt::format(
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"{}/>",
            Num(lx + 6), Num(y - 4), Num(lx + 24), Num(y - 4), s.color,
            s.dashed ? " stroke-dasharray=\"4 3\"" : "");
      }
      out += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", Num(lx + 30), Num(y),
                         XmlEscape(s.name));
    }
    out += "</g>\n";
  }
  out += "</g>\n";
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 (except tab, newline, return).
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(t);
  return ticks;
}

std::string RenderSvg(const Figure& f) {
  const int columns = std::max(1, f.columns);
  const int rows = static_cast<int>((f.panels.size() + static_cast<std::size_t>(columns) - 1) /
                                    static_cast<std::size_t>(columns));
  const double top = f.title.empty() ? 0.0 : kFigureTitle;
  const double width = columns * f.panel_width;
  const double height = top + std::max(rows, 1) * f.panel_height;
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\">\n",
      width, height);
  out += fmt::format("<title>{}</title>\n", XmlEscape(f.title));
  out += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", width, height);
  if (!f.title.empty()) {
    out += fmt::format(
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-family=\"sans-serif\" "
        "font-size=\"15\" font-weight=\"bold\">{}</text>\n",
        0.5 * width, XmlEscape(f.title));
  }
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int col = static_cast<int>(i) % columns;
    const int row = static_cast<int>(i) / columns;
    RenderPanel(f.panels[i], col * f.panel_width, top + row * f.panel_height, f.panel_width,
                f.panel_height, static_cast<int>(i), out);
  }
  out += "</svg>\n";
  return out;
}

void WriteSvg(const Figure& figure, const std::string& path) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw Error(fmt::format("cannot write '{}'", path));
  file << RenderSvg(figure);
  if (!file) throw Error(fmt::format("cannot write '{}'", path));
}

}  // namespace ambidex::report
