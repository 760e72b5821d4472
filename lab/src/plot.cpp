// plot.cpp: the shared frame (layout, ticks, text, legend) drawn with cairo, line plots and
// bar charts on it, and the PNG + SVG output.
#include "hapto/lab/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "hapto/core/png_file.hpp"
#include "plot_internal.hpp"

namespace hapto::lab::plot {
namespace detail {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{25, 25, 25};  // frame, ticks, text and error bars
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kLegendEdge{150, 150, 150};
constexpr int kMinSize = 100, kMaxSize = 8000, kMaxTextScale = 8;
constexpr double kLineWidth = 2.0;                     // data lines, pixels
constexpr double kDashOn = 9.0, kDashOff = 6.0;        // dash pattern, pixels along the line
constexpr double kFontSize = 11.0, kTitleSize = 14.0;  // pixels at text scale 1
constexpr int kMaxTicks = 1000;                        // guard against degenerate steps
const char* const kFontFamily = "DejaVu Sans";

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check_cairo(cairo_status_t s, const std::string& what) {
  if (s != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("plot: " + what + ": " + cairo_status_to_string(s));
  }
}

// valid UTF-8 is kept; control characters and bytes that are not UTF-8 become '?'
std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
      ++i;
      continue;
    }
    const int len = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    bool ok = len > 0 && i + len <= s.size() && c != 0xC0 && c != 0xC1 && c <= 0xF4;
    for (int k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (ok) {
      out.append(s.substr(i, len));
      i += len;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

// text of one size: measured on a scratch surface, drawn with its top-left corner at (x, y)
struct Font {
  double size = kFontSize;
  double ascent = 0, height = 0;  // pixels

  void select(cairo_t* cr) const {
    cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
  }
};

class Measure {
 public:
  Measure()
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1)),
        cr_(cairo_create(surface_.get())) {}
  Font font(double size) {
    Font f;
    f.size = size;
    f.select(cr_.get());
    cairo_font_extents_t e;
    cairo_font_extents(cr_.get(), &e);
    f.ascent = e.ascent;
    f.height = e.ascent + e.descent;
    return f;
  }
  int width(const Font& f, const std::string& s) {
    if (s.empty()) return 0;
    f.select(cr_.get());
    cairo_text_extents_t e;
    const std::string t = printable(s);
    cairo_text_extents(cr_.get(), t.c_str(), &e);
    return static_cast<int>(std::ceil(e.x_advance));
  }

 private:
  Surface surface_;
  Context cr_;
};

void draw_text(cairo_t* cr, const Font& f, double x, double y, const std::string& s, Rgb c) {
  if (s.empty()) return;
  const std::string t = printable(s);
  f.select(cr);
  set_colour(cr, c);
  cairo_move_to(cr, x, y + f.ascent);
  cairo_show_text(cr, t.c_str());
  cairo_new_path(cr);
}

// the pixel (index) of a data point, rounded
struct Pt {
  int x, y;
};
Pt pixel(const PlotFrame& f, double x, double y) {
  const PixelPos p = f.to_pixel(x, y);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

struct Axis {
  double step = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
  int label_width = 0;  // widest label, pixels
};

Axis make_axis(Range r, int target, Measure& m, const Font& font) {
  Axis a;
  a.step = nice_step((r.hi - r.lo) / std::max(target, 3));
  a.ticks = nice_ticks(r.lo, r.hi, a.step);
  for (const double t : a.ticks) {
    a.labels.push_back(format_tick(t, a.step));
    a.label_width = std::max(a.label_width, m.width(font, a.labels.back()));
  }
  return a;
}

// small images get smaller text (down to 60 %), so a 100 px plot still has room for data
double text_shrink(int width, int height) {
  return std::clamp(std::min(width / 500.0, height / 300.0), 0.6, 1.0);
}

int auto_text_scale(int width, int height) {
  return std::clamp(std::min(width / 800, height / 500), 1, kMaxTextScale);
}

struct LegendGeom {
  int pad, sample, row;  // inner padding, width of the line sample, row pitch
};

LegendGeom legend_geom(int s, const Font& font) {
  return {4 * s, 24 * s, static_cast<int>(std::ceil(font.height)) + 3 * s};
}

// counts line samples (every few pixels) that each candidate box would hide.
std::array<int, 4> hidden_samples(const std::vector<Series>& lines, const PlotFrame& f,
                                  const std::array<Box, 4>& boxes) {
  std::array<int, 4> hits{};
  const auto count = [&](double x, double y) {
    const int px = static_cast<int>(std::lround(x)), py = static_cast<int>(std::lround(y));
    for (std::size_t b = 0; b < boxes.size(); ++b) hits[b] += boxes[b].contains(px, py);
  };
  for (const Series& s : lines) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite(s.x[i], s.y[i])) continue;
      const PixelPos p = f.to_pixel(s.x[i], s.y[i]);
      count(p.x, p.y);
      if (i + 1 >= s.x.size() || !finite(s.x[i + 1], s.y[i + 1])) continue;
      const PixelPos q = f.to_pixel(s.x[i + 1], s.y[i + 1]);
      const int steps = static_cast<int>(std::min(1e5, std::hypot(q.x - p.x, q.y - p.y) / 4));
      for (int k = 1; k <= steps; ++k) {
        const double t = static_cast<double>(k) / (steps + 1);
        count(p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t);
      }
    }
  }
  return hits;
}

// legend in the plot corner that hides the least data (top-right on ties).
Box place_legend(const Chart& c, const PlotFrame& f, Measure& m, const Font& font) {
  const int s = f.text_scale;
  const LegendGeom g = legend_geom(s, font);
  int rows = 0, label_width = 0;
  for (const LegendEntry& e : c.legend) {
    if (e.label.empty()) continue;
    ++rows;
    label_width = std::max(label_width, m.width(font, e.label));
  }
  if (rows == 0) return {};
  const int w = 4 * g.pad + g.sample + label_width, h = 2 * g.pad + rows * g.row - 3 * s;
  const int inset = 2 * g.pad;
  const int l = f.area.left + inset, r = f.area.right - inset - w + 1;
  const int t = f.area.top + inset, b = f.area.bottom - inset - h + 1;
  const std::array<Box, 4> boxes{Box{r, t, r + w - 1, t + h - 1}, Box{l, t, l + w - 1, t + h - 1},
                                 Box{r, b, r + w - 1, b + h - 1}, Box{l, b, l + w - 1, b + h - 1}};
  const std::array<int, 4> hits = hidden_samples(c.avoid, f, boxes);
  return boxes[std::min_element(hits.begin(), hits.end()) - hits.begin()];
}

void stroke_line(cairo_t* cr, double x0, double y0, double x1, double y1, Rgb c, double width) {
  set_colour(cr, c);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

void draw_legend(cairo_t* cr, const Chart& c, const PlotFrame& f, const Font& font) {
  if (f.legend.empty()) return;
  const int s = f.text_scale;
  const LegendGeom g = legend_geom(s, font);
  const Box& b = f.legend;
  cairo_save(cr);
  cairo_rectangle(cr, b.left, b.top, b.right - b.left + 1, b.bottom - b.top + 1);
  set_colour(cr, kWhite);
  cairo_fill(cr);
  cairo_rectangle(cr, b.left + 0.5, b.top + 0.5, b.right - b.left, b.bottom - b.top);
  set_colour(cr, kLegendEdge);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  const int x = b.left + g.pad;
  int y = b.top + g.pad;
  for (const LegendEntry& e : c.legend) {
    if (e.label.empty()) continue;
    const double mid = y + font.height / 2;
    if (e.swatch) {
      cairo_rectangle(cr, x, std::round(mid - font.height / 3), g.sample,
                      std::round(2 * font.height / 3));
      set_colour(cr, e.colour);
      cairo_fill(cr);
    } else {
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      if (e.dashed) {
        const double dash[2] = {kDashOn, kDashOff};
        cairo_set_dash(cr, dash, 2, 0);
      }
      stroke_line(cr, x, std::round(mid), x + g.sample, std::round(mid), e.colour, kLineWidth);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    draw_text(cr, font, x + g.sample + 2 * g.pad, y, e.label, kInk);
    y += g.row;
  }
  cairo_restore(cr);
}

// the whole plot on cr, in pixel units
void draw(cairo_t* cr, const Chart& c, const PlotFrame& f, const Painter& under,
          const Painter& over) {
  Measure m;
  const int s = f.text_scale, pad = 6 * s, tick = 4 * s;
  const double k = s * text_shrink(c.width, c.height);
  const Font font = m.font(kFontSize * k), title_font = m.font(kTitleSize * k);
  const Box& a = f.area;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  set_colour(cr, kWhite);
  cairo_paint(cr);

  if (under) {
    cairo_save(cr);
    clip_to_area(cr, f);
    under(cr, f);
    cairo_restore(cr);
  }
  // grid, 1 px on pixel centres
  cairo_save(cr);
  if (c.translucent_grid) {
    cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
  } else {
    set_colour(cr, kGrid);
  }
  cairo_set_line_width(cr, 1.0);
  for (const double t : f.x_ticks) {
    const int px = pixel(f, t, f.y_min).x;
    cairo_move_to(cr, px + 0.5, a.top + 1);
    cairo_line_to(cr, px + 0.5, a.bottom);
  }
  for (const double t : f.y_ticks) {
    const int py = pixel(f, f.x_min, t).y;
    cairo_move_to(cr, a.left + 1, py + 0.5);
    cairo_line_to(cr, a.right, py + 0.5);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  if (over) {
    cairo_save(cr);
    clip_to_area(cr, f);
    over(cr, f);
    cairo_restore(cr);
  }

  // frame, tick marks and tick labels
  set_colour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, a.left + 0.5, a.top + 0.5, a.right - a.left, a.bottom - a.top);
  for (const double t : f.x_ticks) {
    const int px = pixel(f, t, f.y_min).x;
    cairo_move_to(cr, px + 0.5, a.bottom + 1);
    cairo_line_to(cr, px + 0.5, a.bottom + 1 + tick);
  }
  for (const double t : f.y_ticks) {
    const int py = pixel(f, f.x_min, t).y;
    cairo_move_to(cr, a.left - tick, py + 0.5);
    cairo_line_to(cr, a.left, py + 0.5);
  }
  cairo_stroke(cr);
  for (std::size_t i = 0; i < f.x_ticks.size(); ++i) {
    const int px = pixel(f, f.x_ticks[i], f.y_min).x;
    const std::string& label = f.x_tick_labels[i];
    draw_text(cr, font, px + 0.5 - m.width(font, label) / 2.0, a.bottom + tick + pad / 2, label,
              kInk);
  }
  for (std::size_t i = 0; i < f.y_ticks.size(); ++i) {
    const int py = pixel(f, f.x_min, f.y_ticks[i]).y;
    const std::string& label = f.y_tick_labels[i];
    draw_text(cr, font, a.left - tick - pad / 2 - m.width(font, label), py + 0.5 - font.height / 2,
              label, kInk);
  }

  // title (larger when it fits), y label above the axis, x label under the tick labels
  const Font& tf = m.width(title_font, c.title) <= c.width - 2 * pad ? title_font : font;
  draw_text(cr, tf, std::max(pad, (c.width - m.width(tf, c.title)) / 2), pad, c.title, kInk);
  draw_text(cr, font, pad, f.title_bottom, c.y_label, kInk);
  draw_text(cr, font, (a.left + a.right - m.width(font, c.x_label)) / 2.0,
            a.bottom + tick + pad / 2 + std::ceil(font.height) + pad / 2, c.x_label, kInk);

  draw_legend(cr, c, f, font);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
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
      default:
        out += ch;
    }
  }
  return out;
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// the SVG text of the plot; cairo draws text as glyph outlines, so the title is also given
// as the document's <title>
std::string render_svg(const Chart& c, const PlotFrame& f, const Painter& under,
                       const Painter& over) {
  std::string svg;
  {
    Surface surface(cairo_svg_surface_create_for_stream(append_to_string, &svg, c.width, c.height));
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    {
      Context cr(cairo_create(surface.get()));
      draw(cr.get(), c, f, under, over);
      check_cairo(cairo_status(cr.get()), "drawing the SVG");
    }
    cairo_surface_finish(surface.get());
    check_cairo(cairo_surface_status(surface.get()), "finishing the SVG");
  }
  const std::size_t open = svg.find("<svg");
  const std::size_t end = open == std::string::npos ? open : svg.find('>', open);
  if (end == std::string::npos) throw std::runtime_error("plot: cairo wrote no <svg> element");
  svg.insert(end + 1, "\n<title>" + xml_escape(printable(c.title)) + "</title>");
  return svg;
}

// text to path through a unique temporary beside it, renamed over path: a failure leaves
// any existing file at path as it was and removes the temporary
void write_text_atomic(const std::string& path, const std::string& text) {
  std::string tmp = path + ".XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  const char* p = text.data();
  std::size_t left = text.size();
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::chmod(tmp.c_str(), 0644) != 0) err = errno;
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(err));
  }
}

}  // namespace

[[noreturn]] void bad(const char* who, const std::string& what) {
  throw std::invalid_argument(std::string(who) + ": " + what);
}

void check_size(const char* who, int width, int height, int text_scale) {
  if (width < kMinSize || width > kMaxSize || height < kMinSize || height > kMaxSize) {
    bad(who, "width and height must be in [100, 8000], got " + std::to_string(width) + "x" +
                 std::to_string(height));
  }
  if (text_scale < 0 || text_scale > kMaxTextScale) {
    bad(who, "text_scale must be in [0, 8], got " + std::to_string(text_scale));
  }
}

// pads [lo, hi] by 10% of its half width on each side; a zero-width range is widened
// symmetrically.
Range pad_range(const char* who, double lo, double hi) {
  const double mid = lo / 2 + hi / 2;
  double half = hi / 2 - lo / 2;
  if (half <= std::abs(mid) * 1e-12) {
    half = mid != 0 ? std::abs(mid) * 0.1 : 1.0;
  } else {
    half *= 1.1;
  }
  const Range r{mid - half, mid + half};
  if (!std::isfinite(r.hi - r.lo)) bad(who, "data range too large to plot");
  return r;
}

void set_colour(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
}

void clip_to_area(cairo_t* cr, const PlotFrame& f) {
  cairo_rectangle(cr, f.area.left + 1, f.area.top + 1, f.area.right - f.area.left - 1,
                  f.area.bottom - f.area.top - 1);
  cairo_clip(cr);
}

void draw_series(cairo_t* cr, const PlotFrame& f, const std::vector<Series>& series) {
  for (const Series& s : series) {
    cairo_save(cr);
    set_colour(cr, s.colour);
    cairo_set_line_width(cr, kLineWidth);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (s.dashed) {
      const double dash[2] = {kDashOn, kDashOff};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    } else {
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    }
    // one path a series: runs of finite points are its sub-paths; lone points become dots
    std::vector<PixelPos> dots;
    const std::size_t n = s.x.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite(s.x[i], s.y[i])) continue;
      const PixelPos p = f.to_pixel(s.x[i], s.y[i]);
      const bool prev = i > 0 && finite(s.x[i - 1], s.y[i - 1]);
      const bool next = i + 1 < n && finite(s.x[i + 1], s.y[i + 1]);
      if (!prev && !next) {
        dots.push_back(p);
      } else if (!prev) {
        cairo_move_to(cr, p.x + 0.5, p.y + 0.5);
      } else {
        cairo_line_to(cr, p.x + 0.5, p.y + 0.5);
      }
    }
    cairo_stroke(cr);
    for (const PixelPos& p : dots) {
      cairo_rectangle(cr, std::lround(p.x) - 1, std::lround(p.y) - 1, 3, 3);
    }
    cairo_fill(cr);
    cairo_restore(cr);
  }
}

PlotFrame layout(const Chart& c) {
  check_size(c.who, c.width, c.height, c.text_scale);
  PlotFrame f;
  f.x_min = c.x.lo;
  f.x_max = c.x.hi;
  f.y_min = c.y.lo;
  f.y_max = c.y.hi;
  const int s = c.text_scale > 0 ? c.text_scale : auto_text_scale(c.width, c.height);
  f.text_scale = s;
  Measure m;
  const double k = s * text_shrink(c.width, c.height);
  const Font font = m.font(kFontSize * k), title_font = m.font(kTitleSize * k);
  const int ch = static_cast<int>(std::ceil(font.height)), cw = m.width(font, "0");
  const int pad = 6 * s, tick = 4 * s;

  // from the top: title band, horizontal y label, plot area
  int y = pad;
  if (!c.title.empty()) y += static_cast<int>(std::ceil(title_font.height)) + pad;
  f.title_bottom = y;
  if (!c.y_label.empty()) y += ch + pad / 2;
  f.area.top = y + ch / 2;
  // from the bottom: tick marks, tick labels, x label
  f.area.bottom = c.height - 1 - pad - tick - pad / 2 - ch - (c.x_label.empty() ? 0 : pad / 2 + ch);

  // y tick labels set the left margin; x ticks are thinned until their labels fit
  const Axis ya = make_axis(c.y, (f.area.bottom - f.area.top) / (5 * ch), m, font);
  f.area.left = pad + ya.label_width + pad / 2 + tick;
  const int plot_w = c.width - 1 - 2 * pad - f.area.left;
  Axis xa;
  if (c.categories) {
    for (std::size_t i = 0; i < c.category_names.size(); ++i) {
      xa.ticks.push_back(static_cast<double>(i));
      xa.labels.push_back(c.category_names[i]);
      xa.label_width = std::max(xa.label_width, m.width(font, c.category_names[i]));
    }
  } else {
    for (int target = plot_w / (8 * cw);; --target) {
      xa = make_axis(c.x, target, m, font);
      const double spacing = plot_w * xa.step / (c.x.hi - c.x.lo);
      if (target <= 3 || spacing >= xa.label_width + 2 * cw) break;
    }
  }
  f.area.right = c.width - 1 - std::max(2 * pad, xa.label_width / 2 + pad);
  if (f.area.right - f.area.left < 10 || f.area.bottom - f.area.top < 10) {
    bad(c.who, "image too small for its text; increase width/height or lower text_scale");
  }
  f.x_ticks = std::move(xa.ticks);
  f.x_tick_labels = std::move(xa.labels);
  f.y_ticks = ya.ticks;
  f.y_tick_labels = ya.labels;
  f.legend = place_legend(c, f, m, font);
  return f;
}

Image render(const Chart& c, const PlotFrame& f, const Painter& under, const Painter& over) {
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, c.width, c.height));
  check_cairo(cairo_surface_status(surface.get()), "creating the image");
  {
    Context cr(cairo_create(surface.get()));
    draw(cr.get(), c, f, under, over);
    check_cairo(cairo_status(cr.get()), "drawing the image");
  }
  cairo_surface_flush(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  Image img{c.width, c.height,
            std::vector<std::uint8_t>(static_cast<std::size_t>(c.width) * c.height * 3)};
  for (int y = 0; y < c.height; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < c.width; ++x) {
      const std::uint32_t px = row[x];  // xRGB, native endian
      const std::size_t i = (static_cast<std::size_t>(y) * c.width + x) * 3;
      img.rgb[i] = static_cast<std::uint8_t>(px >> 16);
      img.rgb[i + 1] = static_cast<std::uint8_t>(px >> 8);
      img.rgb[i + 2] = static_cast<std::uint8_t>(px);
    }
  }
  return img;
}

void write(const std::string& path, const Chart& c, const PlotFrame& f, const Painter& under,
           const Painter& over) {
  image::write_png(path, render(c, f, under, over));
  write_text_atomic(svg_path_for(path), render_svg(c, f, under, over));
}

}  // namespace detail

using detail::Chart;
using detail::Range;

namespace {

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

constexpr Rgb kErrorInk{25, 25, 25};
constexpr double kGroupWidth = 0.8;  // of the unit spacing between groups

Chart line_chart(const PlotDef& def) {
  Chart c;
  c.who = "render_line_plot";
  detail::check_size(c.who, def.width, def.height, def.text_scale);
  if (def.series.empty()) detail::bad(c.who, "no series to plot");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (std::size_t i = 0; i < def.series.size(); ++i) {
    const Series& s = def.series[i];
    if (s.x.size() != s.y.size()) {
      detail::bad(c.who, "series " + std::to_string(i) + " '" + s.label + "' has " +
                             std::to_string(s.x.size()) + " x values but " +
                             std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t j = 0; j < s.x.size(); ++j) {
      if (!finite(s.x[j], s.y[j])) continue;
      x_lo = std::min(x_lo, s.x[j]);
      x_hi = std::max(x_hi, s.x[j]);
      y_lo = std::min(y_lo, s.y[j]);
      y_hi = std::max(y_hi, s.y[j]);
    }
  }
  if (x_lo > x_hi) detail::bad(c.who, "no finite data points in any series");
  c.title = def.title;
  c.x_label = def.x_label;
  c.y_label = def.y_label;
  c.width = def.width;
  c.height = def.height;
  c.text_scale = def.text_scale;
  c.x = detail::pad_range(c.who, x_lo, x_hi);
  c.y = detail::pad_range(c.who, y_lo, y_hi);
  for (const Series& s : def.series) c.legend.push_back({s.label, s.colour, s.dashed, false});
  c.avoid = def.series;
  return c;
}

detail::Painter line_painter(const PlotDef& def) {
  return [&def](cairo_t* cr, const PlotFrame& f) { detail::draw_series(cr, f, def.series); };
}

std::string bar_name(const BarChartDef& def, std::size_t s, std::size_t g) {
  std::string n = "bar series " + std::to_string(s);
  if (!def.series[s].label.empty()) n += " '" + def.series[s].label + "'";
  if (g < def.groups.size()) n += ", group '" + def.groups[g] + "'";
  return n;
}

Chart bar_chart(const BarChartDef& def) {
  Chart c;
  c.who = "render_bar_chart";
  detail::check_size(c.who, def.width, def.height, def.text_scale);
  if (def.groups.empty()) detail::bad(c.who, "no groups to plot");
  if (def.series.empty()) detail::bad(c.who, "no bar series to plot");
  const std::size_t n = def.groups.size();
  double lo = 0, hi = 0;
  for (std::size_t s = 0; s < def.series.size(); ++s) {
    const BarSeries& b = def.series[s];
    if (b.value.size() != n) {
      detail::bad(c.who, bar_name(def, s, n) + " has " + std::to_string(b.value.size()) +
                             " values for " + std::to_string(n) + " groups");
    }
    if (!b.error.empty() && b.error.size() != n) {
      detail::bad(c.who, bar_name(def, s, n) + " has " + std::to_string(b.error.size()) +
                             " errors for " + std::to_string(n) + " groups");
    }
    for (std::size_t g = 0; g < n; ++g) {
      const double v = b.value[g], e = b.error.empty() ? 0.0 : b.error[g];
      if (!std::isfinite(v)) detail::bad(c.who, bar_name(def, s, g) + ": value is not finite");
      if (!std::isfinite(e) || e < 0) {
        detail::bad(c.who, bar_name(def, s, g) + ": error must be finite and >= 0, got " +
                               std::to_string(e));
      }
      lo = std::min(lo, v - e);
      hi = std::max(hi, v + e);
    }
  }
  c.title = def.title;
  c.x_label = def.x_label;
  c.y_label = def.y_label;
  c.width = def.width;
  c.height = def.height;
  c.text_scale = def.text_scale;
  c.x = {-0.5, static_cast<double>(n) - 0.5};
  // bars stand on zero: the axis starts there when nothing is below it; headroom above for
  // the legend
  const Range padded = detail::pad_range(c.who, lo, hi);
  c.y = {lo < 0 ? padded.lo : 0.0, hi > 0 ? hi + 0.25 * (hi - lo) : padded.hi};
  if (!std::isfinite(c.y.hi - c.y.lo)) detail::bad(c.who, "data range too large to plot");
  c.categories = true;
  c.category_names = def.groups;
  for (std::size_t s = 0; s < def.series.size(); ++s) {
    const BarSeries& b = def.series[s];
    c.legend.push_back({b.label, b.colour, false, true});
    for (std::size_t g = 0; g < n; ++g) {
      const BarSlot slot = bar_slot(def, g, s);
      const double top = b.value[g] + (b.error.empty() ? 0.0 : b.error[g]);
      c.avoid.push_back(
          Series{"", {slot.x_left, slot.x_left, slot.x_right, slot.x_right}, {0.0, top, top, 0.0}});
    }
  }
  return c;
}

detail::Painter bar_painter(const BarChartDef& def) {
  return [&def](cairo_t* cr, const PlotFrame& f) {
    for (std::size_t s = 0; s < def.series.size(); ++s) {
      const BarSeries& b = def.series[s];
      for (std::size_t g = 0; g < def.groups.size(); ++g) {
        // each bar its own path, edges on pixel boundaries
        const BarSlot slot = bar_slot(def, g, s);
        const double l = std::round(f.to_pixel(slot.x_left, 0).x + 0.5);
        const double r = std::round(f.to_pixel(slot.x_right, 0).x + 0.5);
        const double top = std::round(f.to_pixel(0, b.value[g]).y);
        const double base = std::round(f.to_pixel(0, 0).y);
        cairo_rectangle(cr, l, std::min(top, base), std::max(1.0, r - l),
                        std::max(1.0, std::abs(base - top)));
        detail::set_colour(cr, b.colour);
        cairo_fill(cr);
      }
    }
    // error bars over the bars: a stem and two whiskers, 1 px on pixel centres
    const int s_px = std::max(1, f.text_scale);
    for (std::size_t s = 0; s < def.series.size(); ++s) {
      const BarSeries& b = def.series[s];
      if (b.error.empty()) continue;
      for (std::size_t g = 0; g < def.groups.size(); ++g) {
        const BarSlot slot = bar_slot(def, g, s);
        const double mid = (slot.x_left + slot.x_right) / 2;
        const double cx = std::round(f.to_pixel(mid, 0).x) + 0.5;
        const double half = std::max(
            2.0, std::round(0.25 * (f.to_pixel(slot.x_right, 0).x - f.to_pixel(slot.x_left, 0).x)));
        const double y0 = std::round(f.to_pixel(0, b.value[g] - b.error[g]).y) + 0.5;
        const double y1 = std::round(f.to_pixel(0, b.value[g] + b.error[g]).y) + 0.5;
        detail::set_colour(cr, kErrorInk);
        cairo_set_line_width(cr, s_px);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        cairo_move_to(cr, cx, y0);
        cairo_line_to(cr, cx, y1);
        cairo_move_to(cr, cx - half, y0);
        cairo_line_to(cr, cx + half + 1, y0);
        cairo_move_to(cr, cx - half, y1);
        cairo_line_to(cr, cx + half + 1, y1);
        cairo_stroke(cr);
      }
    }
  };
}

}  // namespace

PixelPos PlotFrame::to_pixel(double x, double y) const {
  const double fx = (x - x_min) / (x_max - x_min), fy = (y - y_min) / (y_max - y_min);
  return {area.left + fx * (area.right - area.left), area.bottom - fy * (area.bottom - area.top)};
}

double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1.0;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / base, eps = 1e-9;
  return (f <= 1 + eps ? 1 : f <= 2 + eps ? 2 : f <= 5 + eps ? 5 : 10) * base;
}

std::vector<double> nice_ticks(double lo, double hi, double step) {
  std::vector<double> out;
  if (!(step > 0) || !std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return out;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  if (!(last - first < detail::kMaxTicks)) return out;
  for (int k = 0; k <= static_cast<int>(last - first); ++k) {
    const double v = (first + k) * step;
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);  // no "-0"
  }
  return out;
}

std::string format_tick(double value, double step) {
  if (!(step > 0) || !std::isfinite(step)) step = 1;
  if (std::abs(value) < step * 1e-9) value = 0;
  // fixed notation with as many decimals as the step needs, %g style for extreme magnitudes
  const int k = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double mag = std::max(std::abs(value), step);
  char buf[64];
  if (k >= -4 && mag < 1e6) {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -k), value);
  } else {
    const int e = static_cast<int>(std::floor(std::log10(mag) + 1e-9));
    std::snprintf(buf, sizeof buf, "%.*g", std::clamp(e - k + 1, 1, 15), value);
  }
  return buf;
}

std::string svg_path_for(const std::string& png_path) {
  return std::filesystem::path(png_path).replace_extension(".svg").string();
}

PlotFrame layout_plot(const PlotDef& def) { return detail::layout(line_chart(def)); }

Image render_line_plot(const PlotDef& def) {
  const Chart c = line_chart(def);
  return detail::render(c, detail::layout(c), nullptr, line_painter(def));
}

void write_line_plot_png(const std::string& path, const PlotDef& def) {
  const Chart c = line_chart(def);
  detail::write(path, c, detail::layout(c), nullptr, line_painter(def));
}

BarSlot bar_slot(const BarChartDef& def, std::size_t group, std::size_t series) {
  const double n = static_cast<double>(std::max<std::size_t>(1, def.series.size()));
  const double w = kGroupWidth / n, left = static_cast<double>(group) - kGroupWidth / 2;
  return {left + w * static_cast<double>(series), left + w * static_cast<double>(series + 1)};
}

PlotFrame layout_bar_chart(const BarChartDef& def) { return detail::layout(bar_chart(def)); }

Image render_bar_chart(const BarChartDef& def) {
  const Chart c = bar_chart(def);
  return detail::render(c, detail::layout(c), nullptr, bar_painter(def));
}

void write_bar_chart_png(const std::string& path, const BarChartDef& def) {
  const Chart c = bar_chart(def);
  detail::write(path, c, detail::layout(c), nullptr, bar_painter(def));
}

}  // namespace hapto::lab::plot
