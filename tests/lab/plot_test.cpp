// plots drawn with cairo: the PNGs are decoded back (hapto::image::read_png) and checked
// against the layout's axis mapping; the SVGs beside them are parsed as XML.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "hapto/core/png_file.hpp"
#include "hapto/lab/plot.hpp"
#include "hapto/lab/plot_map.hpp"

namespace hapto::image {
// readable failure messages for pixel comparisons
std::ostream& operator<<(std::ostream& os, const Rgb& c) {
  return os << "rgb(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ")";
}
}  // namespace hapto::image

namespace hapto::lab::plot {

namespace {

namespace fs = std::filesystem;
using image::read_png;
using image::write_png;

constexpr Rgb kRed{200, 30, 40};
constexpr Rgb kBlue{30, 60, 200};
constexpr Rgb kGreen{20, 150, 60};
constexpr Rgb kWhite{255, 255, 255};
const double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr Rgb kGridColour{225, 225, 225};

// white paper or a grid line: nothing drawn there
bool background(Rgb c) { return c == kWhite || c == kGridColour; }

bool dark(Rgb c) { return c.r < 128 && c.g < 128 && c.b < 128; }

// within tol of ref in every channel (anti-aliased edges blend towards the background)
bool near(Rgb c, Rgb ref, int tol = 40) {
  return std::abs(c.r - ref.r) <= tol && std::abs(c.g - ref.g) <= tol &&
         std::abs(c.b - ref.b) <= tol;
}

int round_px(double v) { return static_cast<int>(std::lround(v)); }

Series line(std::string label, double x0, double x1, double y0, double y1, Rgb c, int n = 11) {
  Series s{std::move(label), {}, {}, c};
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    s.x.push_back(x0 + (x1 - x0) * t);
    s.y.push_back(y0 + (y1 - y0) * t);
  }
  return s;
}

// a flat red series at y = -2 under a rising blue one, so the red row is far from the legend
PlotDef two_series(bool red_dashed = false) {
  PlotDef def;
  def.title = "Torques";
  def.x_label = "time [s]";
  def.y_label = "torque [Nm]";
  def.series = {line("flat", 0, 10, -2, -2, kRed), line("rising", 0, 10, 0, 5, kBlue)};
  def.series[0].dashed = red_dashed;
  return def;
}

// whether each pixel along the row of y = -2 between x = 0 and x = 10 is red
std::vector<bool> red_row(const PlotDef& def) {
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const int row = round_px(f.to_pixel(0, -2).y);
  std::vector<bool> red;
  for (int x = round_px(f.to_pixel(0, -2).x); x <= round_px(f.to_pixel(10, -2).x); ++x) {
    if (!f.legend.contains(x, row)) red.push_back(near(img.at(x, row), kRed, 60));
  }
  return red;
}

template <class F>
void expect_throws_invalid(F&& render, const std::string& needle) {
  try {
    render();
    ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

void expect_invalid(const PlotDef& def, const std::string& needle) {
  expect_throws_invalid([&] { render_line_plot(def); }, needle);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int dark_in(const Image& img, Box b) {
  int n = 0;
  for (int y = b.top; y <= b.bottom; ++y)
    for (int x = b.left; x <= b.right; ++x) n += dark(img.at(x, y));
  return n;
}

// ---- a small XML reader: well-formedness and the <path> elements' styles

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  // character data directly inside (for <title>)
  std::string attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return v;
    return {};
  }
};

// every element of doc in document order; throws std::runtime_error if doc is not well-formed
// (unbalanced or crossed tags, unquoted attributes, stray '<' or '&', text after the root)
std::vector<XmlElement> parse_xml(const std::string& doc) {
  std::vector<XmlElement> all;
  std::vector<std::string> open;
  std::vector<std::size_t> open_index;
  bool root_seen = false;
  std::size_t i = 0;
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("XML at byte " + std::to_string(i) + ": " + why);
  };
  const auto check_text = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      if (doc[k] == '&') {
        const std::size_t semi = doc.find(';', k);
        if (semi == std::string::npos || semi - k > 8) fail("bad entity");
      }
      if (open.empty() && !std::isspace(static_cast<unsigned char>(doc[k])))
        fail("text outside the root element");
    }
  };
  while (i < doc.size()) {
    const std::size_t lt = doc.find('<', i);
    const std::size_t end_text = lt == std::string::npos ? doc.size() : lt;
    check_text(i, end_text);
    if (!open_index.empty()) all[open_index.back()].text += doc.substr(i, end_text - i);
    if (lt == std::string::npos) break;
    i = lt;
    if (doc.compare(i, 4, "<!--") == 0) {
      const std::size_t e = doc.find("-->", i);
      if (e == std::string::npos) fail("unterminated comment");
      i = e + 3;
    } else if (doc.compare(i, 2, "<?") == 0) {
      const std::size_t e = doc.find("?>", i);
      if (e == std::string::npos) fail("unterminated declaration");
      i = e + 2;
    } else if (doc.compare(i, 2, "</") == 0) {
      const std::size_t e = doc.find('>', i);
      if (e == std::string::npos) fail("unterminated end tag");
      const std::string name = doc.substr(i + 2, e - i - 2);
      if (open.empty() || open.back() != name) fail("end tag </" + name + "> does not match");
      open.pop_back();
      open_index.pop_back();
      i = e + 1;
    } else {
      if (open.empty() && root_seen) fail("second root element");
      std::size_t k = i + 1;
      while (k < doc.size() && !std::isspace(static_cast<unsigned char>(doc[k])) && doc[k] != '>' &&
             doc[k] != '/')
        ++k;
      XmlElement el;
      el.name = doc.substr(i + 1, k - i - 1);
      if (el.name.empty()) fail("empty tag name");
      bool self_closing = false;
      for (;;) {
        while (k < doc.size() && std::isspace(static_cast<unsigned char>(doc[k]))) ++k;
        if (k >= doc.size()) fail("unterminated tag");
        if (doc[k] == '>') break;
        if (doc.compare(k, 2, "/>") == 0) {
          self_closing = true;
          ++k;
          break;
        }
        const std::size_t eq = doc.find('=', k);
        if (eq == std::string::npos || eq + 1 >= doc.size()) fail("attribute without value");
        const std::string key = doc.substr(k, eq - k);
        const char q = doc[eq + 1];
        if (q != '"' && q != '\'') fail("unquoted attribute " + key);
        const std::size_t close = doc.find(q, eq + 2);
        if (close == std::string::npos) fail("unterminated attribute " + key);
        const std::string value = doc.substr(eq + 2, close - eq - 2);
        if (value.find('<') != std::string::npos) fail("'<' in attribute " + key);
        el.attributes.emplace_back(key, value);
        k = close + 1;
      }
      root_seen = true;
      all.push_back(el);
      if (!self_closing) {
        open.push_back(el.name);
        open_index.push_back(all.size() - 1);
      }
      i = k + 1;
    }
  }
  if (!open.empty()) throw std::runtime_error("XML: <" + open.back() + "> never closed");
  if (!root_seen) throw std::runtime_error("XML: no root element");
  return all;
}

// the colour of `prop` ("stroke" or "fill") in an SVG style, as cairo writes it:
// "stroke:rgb(78.4%,11.7%,15.6%)" (or plain 0-255 numbers); false when there is none
bool style_colour(const std::string& style, const std::string& prop, Rgb& out) {
  const std::string key = prop + ":rgb(";
  std::size_t at = style.find(key);
  if (at == std::string::npos || (at > 0 && style[at - 1] != ';')) return false;
  at += key.size();
  std::uint8_t ch[3];
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    double v = std::strtod(style.c_str() + at, &end);
    if (*end == '%') {
      v *= 2.55;
      ++end;
    }
    ch[k] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    at = static_cast<std::size_t>(end - style.c_str()) + 1;  // past ',' or ')'
  }
  out = {ch[0], ch[1], ch[2]};
  return true;
}

// <path> elements whose stroke or fill is colour c
int paths_in(const std::vector<XmlElement>& svg, const std::string& prop, Rgb c) {
  int n = 0;
  for (const XmlElement& e : svg) {
    Rgb got;
    if (e.name == "path" && style_colour(e.attribute("style"), prop, got) && near(got, c, 1)) ++n;
  }
  return n;
}

const XmlElement* find_element(const std::vector<XmlElement>& svg, const std::string& name) {
  for (const XmlElement& e : svg)
    if (e.name == name) return &e;
  return nullptr;
}

class PlotFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hapto_plot_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// ---- ticks

TEST(PlotTicks, NiceStepRoundsUpTo125) {
  EXPECT_DOUBLE_EQ(nice_step(0.3), 0.5);
  EXPECT_DOUBLE_EQ(nice_step(0.11), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(1.0), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(7.0), 10.0);
  EXPECT_DOUBLE_EQ(nice_step(4.2e-4), 5e-4);
  EXPECT_DOUBLE_EQ(nice_step(1.5e6), 2e6);
}

TEST(PlotTicks, NiceTicksAreMultiplesInsideTheRange) {
  const std::vector<double> t = nice_ticks(-0.33, 1.07, 0.2);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_DOUBLE_EQ(t.front(), -0.2);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_FALSE(std::signbit(t[1])) << "zero tick must not be -0";
  EXPECT_TRUE(nice_ticks(0, 1, 0).empty());
}

TEST(PlotTicks, FormatTick) {
  EXPECT_EQ(format_tick(-0.25, 0.05), "-0.25");
  EXPECT_EQ(format_tick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(format_tick(1500, 500), "1500");
  EXPECT_EQ(format_tick(1e-5, 1e-5), "1e-05");
  EXPECT_EQ(format_tick(2.5e-5, 5e-6), "2.5e-05");
  EXPECT_EQ(format_tick(2e6, 1e6), "2e+06");
}

// ---- line plots

TEST(PlotRender, ImageHasRequestedSize) {
  PlotDef def = two_series();
  def.width = 640;
  def.height = 360;
  const Image img = render_line_plot(def);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 360);
  EXPECT_EQ(img.rgb.size(), 640u * 360u * 3u);
  EXPECT_THROW(img.at(640, 0), std::out_of_range);
}

TEST(PlotRender, BackgroundIsWhite) {
  const PlotDef def = two_series();
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  EXPECT_EQ(img.at(img.width - 1, img.height - 1), kWhite);
  // inside the frame, between the first two grid lines of each axis, away from both lines
  ASSERT_GE(f.x_ticks.size(), 2u);
  ASSERT_GE(f.y_ticks.size(), 2u);
  const PixelPos p = f.to_pixel((f.x_ticks[0] + f.x_ticks[1]) / 2,
                                (f.y_ticks.end()[-1] + f.y_ticks.end()[-2]) / 2);
  ASSERT_FALSE(f.legend.contains(round_px(p.x), round_px(p.y)));
  EXPECT_EQ(img.at(round_px(p.x), round_px(p.y)), kWhite);
}

TEST(PlotRender, FlatSeriesLiesOnItsRow) {
  const PlotDef def = two_series();
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const std::vector<bool> red = red_row(def);
  ASSERT_GT(red.size(), 300u);
  for (std::size_t i = 0; i < red.size(); ++i) EXPECT_TRUE(red[i]) << "column " << i;
  // the row itself is fully covered: the exact colour; 2 px wide, blended edges, not more
  const PixelPos mid = f.to_pixel(5, -2);
  const int x = round_px(mid.x), y = round_px(mid.y);
  EXPECT_EQ(img.at(x, y), kRed);
  EXPECT_TRUE(background(img.at(x, y - 2))) << img.at(x, y - 2);
  EXPECT_TRUE(background(img.at(x, y + 2))) << img.at(x, y + 2);
}

// from the written PNG: each series' colour lies on its data and nowhere else
TEST_F(PlotFiles, SeriesColourAppearsWhereItsDataMapsAndNowhereElse) {
  const PlotDef def = two_series();
  write_line_plot_png(at("plot.png"), def);
  const Image img = read_png(at("plot.png"));
  const PlotFrame f = layout_plot(def);
  ASSERT_EQ(img.width, def.width);
  ASSERT_EQ(img.height, def.height);
  for (const Series& s : def.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const PixelPos p = f.to_pixel(s.x[i], s.y[i]);
      EXPECT_TRUE(near(img.at(round_px(p.x), round_px(p.y)), s.colour, 60))
          << s.label << " point " << i << ": " << img.at(round_px(p.x), round_px(p.y));
    }
  }
  // red-ish or blue-ish pixels anywhere but within 3 px of their line (or in the legend)
  const int red_row_y = round_px(f.to_pixel(0, -2).y);
  int stray_red = 0, stray_blue = 0, red_total = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (f.legend.contains(x, y)) continue;
      const Rgb c = img.at(x, y);
      if (near(c, kRed, 60)) {
        ++red_total;
        stray_red += std::abs(y - red_row_y) > 3;
      }
      if (near(c, kBlue, 60)) {
        // the blue line: y = x / 2 in data units
        const double dx = (x - f.area.left) * (f.x_max - f.x_min) / (f.area.right - f.area.left);
        const double expected = f.to_pixel(f.x_min + dx, (f.x_min + dx) / 2).y;
        stray_blue += std::abs(y - expected) > 3;
      }
    }
  }
  EXPECT_GT(red_total, 300);
  EXPECT_EQ(stray_red, 0);
  EXPECT_EQ(stray_blue, 0);
}

TEST(PlotRender, DashedSeriesHasGaps) {
  const std::vector<bool> red = red_row(two_series(/*red_dashed=*/true));
  int on = 0, gaps = 0, longest_gap = 0, run = 0;
  for (std::size_t i = 0; i < red.size(); ++i) {
    on += red[i];
    run = red[i] ? 0 : run + 1;
    longest_gap = std::max(longest_gap, run);
    gaps += i > 0 && red[i - 1] && !red[i];
  }
  EXPECT_GT(on, static_cast<int>(red.size()) / 3);
  EXPECT_GE(gaps, 10);
  EXPECT_GE(longest_gap, 4);
}

TEST(PlotRender, NonFinitePointBreaksTheLine) {
  PlotDef def = two_series();
  def.series[0].y[5] = kNaN;  // x = 5
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const int row = round_px(f.to_pixel(0, -2).y);
  const int x4 = round_px(f.to_pixel(4, -2).x), x6 = round_px(f.to_pixel(6, -2).x);
  for (int x = x4 + 3; x < x6 - 2; ++x) {
    EXPECT_TRUE(background(img.at(x, row))) << "column " << x << ": " << img.at(x, row);
  }
  EXPECT_EQ(img.at(x4 - 5, row), kRed);
  EXPECT_EQ(img.at(x6 + 5, row), kRed);
}

TEST(PlotRender, HysteresisLoopCoversEveryVertex) {
  PlotDef def;
  Series loop{"loop", {}, {}, kRed};
  for (int i = 0; i <= 60; ++i) {
    const double t = 2 * std::numbers::pi * i / 60;
    loop.x.push_back(std::sin(t));
    loop.y.push_back(std::sin(t - 0.8));
  }
  def.series = {loop};
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  for (std::size_t i = 0; i < loop.x.size(); ++i) {
    const PixelPos p = f.to_pixel(loop.x[i], loop.y[i]);
    if (f.legend.contains(round_px(p.x), round_px(p.y))) continue;
    EXPECT_TRUE(near(img.at(round_px(p.x), round_px(p.y)), kRed, 60)) << "vertex " << i;
  }
}

TEST(PlotRender, TitleAndTickLabelsDrawText) {
  PlotDef def = two_series();
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  // the title is centred in its band: dark pixels in its middle third, none at the far ends
  const Box title_band{0, 0, def.width - 1, f.title_bottom - 1};
  EXPECT_GT(dark_in(img, {def.width / 3, 0, 2 * def.width / 3, f.title_bottom - 1}), 30);
  EXPECT_EQ(dark_in(img, {0, 0, def.width / 4, f.title_bottom - 1}), 0);
  EXPECT_EQ(dark_in(img, title_band),
            dark_in(img, {def.width / 4, 0, 3 * def.width / 4, f.title_bottom - 1}));
  EXPECT_GT(dark_in(img, {0, f.area.top, f.area.left - 6, f.area.bottom}), 30) << "y tick labels";
  EXPECT_GT(dark_in(img, {f.area.left, f.area.bottom + 6, f.area.right, def.height - 1}), 30);

  // a longer title has more ink; no title, no ink above the plot
  PlotDef longer = def;
  longer.title = "Torques of all three joints";
  EXPECT_GT(dark_in(render_line_plot(longer), title_band), dark_in(img, title_band) * 2);
  def.title.clear();
  def.y_label.clear();
  const PlotFrame g = layout_plot(def);
  EXPECT_EQ(dark_in(render_line_plot(def), {0, 0, def.width - 1, g.area.top - 5}), 0);
}

TEST(PlotRender, LegendShowsEachLabelledSeries) {
  PlotDef def = two_series();
  const PlotFrame f = layout_plot(def);
  ASSERT_FALSE(f.legend.empty());
  EXPECT_TRUE(f.area.contains(f.legend.left, f.legend.top));
  EXPECT_TRUE(f.area.contains(f.legend.right, f.legend.bottom));
  const Image img = render_line_plot(def);
  int red = 0, blue = 0, text = 0;
  for (int y = f.legend.top + 1; y < f.legend.bottom; ++y) {
    for (int x = f.legend.left + 1; x < f.legend.right; ++x) {
      red += img.at(x, y) == kRed;
      blue += img.at(x, y) == kBlue;
      text += dark(img.at(x, y));
    }
  }
  EXPECT_GT(red, 20);
  EXPECT_GT(blue, 20);
  EXPECT_GT(text, 40);
  for (Series& s : def.series) s.label.clear();
  EXPECT_TRUE(layout_plot(def).legend.empty());
}

TEST(PlotRender, RangeIsPaddedAndZeroWidthExpanded) {
  PlotDef def;
  def.series = {line("", 0, 10, 3, 3, kRed)};
  const PlotFrame f = layout_plot(def);
  EXPECT_NEAR(f.x_min, -0.5, 1e-12);
  EXPECT_NEAR(f.x_max, 10.5, 1e-12);
  EXPECT_LT(f.y_min, 3);
  EXPECT_NEAR(f.y_max - 3, 3 - f.y_min, 1e-12);
  EXPECT_NEAR(f.to_pixel(0, 3).y, (f.area.top + f.area.bottom) / 2.0, 1e-9);

  def.series = {Series{"dot", {0}, {0}, kRed}};  // a single point still renders as a dot
  const PlotFrame g = layout_plot(def);
  const PixelPos p = g.to_pixel(0, 0);
  EXPECT_EQ(render_line_plot(def).at(round_px(p.x), round_px(p.y)), kRed);
}

TEST(PlotRender, SmallestAndLargeTextImagesRender) {
  PlotDef def = two_series();
  def.width = def.height = 100;
  EXPECT_NO_THROW(render_line_plot(def));
  def.width = 1600;
  def.height = 1000;
  EXPECT_EQ(layout_plot(def).text_scale, 2);
  EXPECT_NO_THROW(render_line_plot(def));
}

TEST(PlotRender, NonAsciiAndControlCharactersDoNotBreakText) {
  PlotDef def = two_series();
  def.title = "F \xC2\xB1 std \x01 bad \xFF\xFE utf-8";  // ±, a control byte, invalid bytes
  const PlotFrame f = layout_plot(def);
  EXPECT_GT(dark_in(render_line_plot(def), {0, 0, def.width - 1, f.title_bottom - 1}), 60);
}

TEST(PlotRender, InvalidInputThrows) {
  PlotDef def = two_series();
  def.series[1].y.pop_back();
  expect_invalid(def, "11 x values but 10 y values");

  const std::vector<std::pair<int, int>> bad_sizes{{99, 500}, {8001, 500}, {800, 99}, {800, 8001}};
  for (const auto& [w, h] : bad_sizes) {
    def = two_series();
    def.width = w;
    def.height = h;
    expect_invalid(def, "width and height must be in [100, 8000]");
  }
  def = two_series();
  def.series.clear();
  expect_invalid(def, "no series");

  def = two_series();
  for (Series& s : def.series) std::fill(s.y.begin(), s.y.end(), kNaN);
  expect_invalid(def, "no finite data points");
  def.series = {Series{"empty", {}, {}}};
  expect_invalid(def, "no finite data points");
  // an empty series beside a real one is skipped
  def.series = {Series{"empty", {}, {}}, line("real", 0, 1, 0, 1, kRed)};
  EXPECT_NO_THROW(render_line_plot(def));

  def = two_series();
  def.text_scale = 9;
  expect_invalid(def, "text_scale");
  def.text_scale = 8;
  def.width = def.height = 100;
  expect_invalid(def, "too small");
}

// ---- bar charts (Fig. 11: mean and standard deviation per Table I point)

BarChartDef three_points() {
  BarChartDef def;
  def.title = "Residual per point";
  def.x_label = "point";
  def.y_label = "|F| [N]";
  def.groups = {"1", "2", "3"};
  def.series = {BarSeries{"nominal", {0.4, 0.9, 0.6}, {0.10, 0.20, 0.05}, kRed},
                BarSeries{"identified", {0.2, 0.3, 0.5}, {0.05, 0.15, 0.10}, kBlue}};
  return def;
}

// the first row (from the top of the plot area) in column x with colour c, or -1
int first_row_with(const Image& img, const PlotFrame& f, int x, Rgb c) {
  for (int y = f.area.top + 1; y < f.area.bottom; ++y)
    if (!f.legend.contains(x, y) && near(img.at(x, y), c, 10)) return y;
  return -1;
}

TEST_F(PlotFiles, BarTopsAndWhiskersSitAtValueAndError) {
  const BarChartDef def = three_points();
  write_bar_chart_png(at("bars.png"), def);
  const Image img = read_png(at("bars.png"));
  const PlotFrame f = layout_bar_chart(def);
  ASSERT_EQ(img.width, def.width);
  ASSERT_EQ(img.height, def.height);
  EXPECT_DOUBLE_EQ(f.y_min, 0.0) << "bars stand on zero";
  ASSERT_EQ(f.x_tick_labels, def.groups);
  for (std::size_t s = 0; s < def.series.size(); ++s) {
    const BarSeries& b = def.series[s];
    for (std::size_t g = 0; g < def.groups.size(); ++g) {
      SCOPED_TRACE(b.label + " group " + def.groups[g]);
      const BarSlot slot = bar_slot(def, g, s);
      const double w = slot.x_right - slot.x_left;
      // the bar's top, away from the error bar (which spans the middle half)
      const int side = round_px(f.to_pixel(slot.x_left + 0.1 * w, 0).x);
      const int top = first_row_with(img, f, side, b.colour);
      ASSERT_GE(top, 0) << "no bar";
      EXPECT_NEAR(top, f.to_pixel(0, b.value[g]).y, 2.0);
      // filled down to the axis
      EXPECT_TRUE(near(img.at(side, f.area.bottom - 2), b.colour, 10));
      // right of the bar's right edge: not this bar's colour
      const int outside = round_px(f.to_pixel(slot.x_right, 0).x) + 3;
      if (s + 1 == def.series.size()) {
        EXPECT_EQ(first_row_with(img, f, outside, b.colour), -1);
      }

      // the whiskers: in a column on the whisker but off the stem, dark pixels only at
      // value - error and value + error
      const int whisker_x = round_px(f.to_pixel(slot.x_left + 0.6 * w, 0).x);
      std::vector<int> dark_rows;
      for (int y = f.area.top + 1; y < f.area.bottom; ++y)
        if (!f.legend.contains(whisker_x, y) && dark(img.at(whisker_x, y))) dark_rows.push_back(y);
      ASSERT_FALSE(dark_rows.empty());
      const double hi = f.to_pixel(0, b.value[g] + b.error[g]).y;
      const double lo = f.to_pixel(0, b.value[g] - b.error[g]).y;
      for (const int y : dark_rows) {
        EXPECT_TRUE(std::abs(y - hi) <= 2 || std::abs(y - lo) <= 2) << "dark at row " << y;
      }
      EXPECT_NEAR(dark_rows.front(), hi, 2.0);
      EXPECT_NEAR(dark_rows.back(), lo, 2.0);
      // the stem joins them at the bar's centre
      const int cx = round_px(f.to_pixel((slot.x_left + slot.x_right) / 2, 0).x);
      const int mid_y = round_px((hi + lo) / 2);
      EXPECT_TRUE(dark(img.at(cx, mid_y)) || dark(img.at(cx + 1, mid_y)));
    }
  }
}

TEST(PlotBars, LegendHasASwatchPerSeries) {
  const BarChartDef def = three_points();
  const PlotFrame f = layout_bar_chart(def);
  ASSERT_FALSE(f.legend.empty());
  const Image img = render_bar_chart(def);
  int red = 0, blue = 0;
  for (int y = f.legend.top + 1; y < f.legend.bottom; ++y) {
    for (int x = f.legend.left + 1; x < f.legend.right; ++x) {
      red += img.at(x, y) == kRed;
      blue += img.at(x, y) == kBlue;
    }
  }
  EXPECT_GT(red, 50);
  EXPECT_GT(blue, 50);
}

TEST(PlotBars, BadInputIsRefusedNamingSeriesAndGroup) {
  BarChartDef def = three_points();
  def.series[1].value[1] = kNaN;
  expect_throws_invalid([&] { render_bar_chart(def); }, "bar series 1 'identified', group '2'");
  expect_throws_invalid([&] { render_bar_chart(def); }, "not finite");
  def = three_points();
  def.series[0].error[2] = -0.1;
  expect_throws_invalid([&] { render_bar_chart(def); }, "group '3': error must be finite and >= 0");
  def = three_points();
  def.series[0].error[0] = std::numeric_limits<double>::infinity();
  expect_throws_invalid([&] { render_bar_chart(def); }, "error must be finite");
  def = three_points();
  def.series[0].value.pop_back();
  expect_throws_invalid([&] { render_bar_chart(def); }, "has 2 values for 3 groups");
  def = three_points();
  def.series[1].error = {0.1};
  expect_throws_invalid([&] { render_bar_chart(def); }, "has 1 errors for 3 groups");
  def = three_points();
  def.groups.clear();
  expect_throws_invalid([&] { render_bar_chart(def); }, "no groups");
  def = three_points();
  def.series.clear();
  expect_throws_invalid([&] { render_bar_chart(def); }, "no bar series");
  def = three_points();
  def.width = 50;
  expect_throws_invalid([&] { render_bar_chart(def); }, "width and height must be in [100, 8000]");
  // no error bars at all is fine
  def = three_points();
  for (BarSeries& s : def.series) s.error.clear();
  EXPECT_NO_THROW(render_bar_chart(def));
}

// ---- the SVG beside each PNG

TEST_F(PlotFiles, LinePlotSvgIsWellFormedWithTitleAndOnePathPerSeries) {
  const PlotDef def = two_series(/*red_dashed=*/true);
  write_line_plot_png(at("plot.png"), def);
  ASSERT_TRUE(fs::exists(at("plot.svg")));
  const std::vector<XmlElement> svg = parse_xml(slurp(at("plot.svg")));
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.front().name, "svg");
  EXPECT_EQ(svg.front().attribute("width"), std::to_string(def.width) + "px");
  const XmlElement* title = find_element(svg, "title");
  ASSERT_NE(title, nullptr);
  EXPECT_EQ(title->text, "Torques");
  // each labelled series: its line and its legend sample
  EXPECT_EQ(paths_in(svg, "stroke", kRed), 2);
  EXPECT_EQ(paths_in(svg, "stroke", kBlue), 2);
  EXPECT_EQ(paths_in(svg, "stroke", kGreen), 0);
  // and the SVG is the same plot as the PNG beside it
  EXPECT_TRUE(read_png(at("plot.png")).rgb == render_line_plot(def).rgb);
}

TEST_F(PlotFiles, BarChartSvgHasOnePathPerBar) {
  BarChartDef def = three_points();
  def.title = "Fig. 11 <residual> & \"spread\"";  // escaped in the SVG's title
  write_bar_chart_png(at("fig11.png"), def);
  const std::vector<XmlElement> svg = parse_xml(slurp(at("fig11.svg")));
  const XmlElement* title = find_element(svg, "title");
  ASSERT_NE(title, nullptr);
  EXPECT_EQ(title->text, "Fig. 11 &lt;residual&gt; &amp; &quot;spread&quot;");
  // one filled path per bar, plus the legend swatch
  EXPECT_EQ(paths_in(svg, "fill", kRed), 3 + 1);
  EXPECT_EQ(paths_in(svg, "fill", kBlue), 3 + 1);
}

TEST_F(PlotFiles, MapWritesCellsAndSvg) {
  MapDef def;
  def.title = "map";
  def.x = {0, 1, 2, 3};
  def.y = {0, 1};
  def.value = {-1, -1, 1, 1, -1, -1, 1, kNaN};
  def.overlay = {Series{"boundary", {1.5, 1.5}, {0, 1}, kGreen}};
  write_map_png(at("map.png"), def);
  const Image img = read_png(at("map.png"));
  EXPECT_TRUE(img.rgb == render_map(def).rgb);
  EXPECT_NO_THROW(parse_xml(slurp(at("map.svg"))));
  // a stable (blue) cell left of the boundary, an unstable (red) one right of it
  int blue = 0, red = 0, green = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const Rgb c{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
    blue += near(c, diverging_colour(-1, 1), 2);
    red += near(c, diverging_colour(1, 1), 2);
    green += near(c, kGreen, 2);
  }
  EXPECT_GT(blue, 1000);
  EXPECT_GT(red, 1000);
  EXPECT_GT(green, 100);
  def.y = {0, 2, 3};
  def.value.resize(12, 0.0);
  expect_throws_invalid([&] { render_map(def); }, "y must be evenly spaced");
}

// a force map: sequential colours from the floor (pale) to the limit (dark), each darker than
// the last, and the scale's bands in the legend, one swatch each in its band's colour
TEST_F(PlotFiles, SequentialMapDarkensWithTheValueAndShowsItsScale) {
  const auto darkness = [](Rgb c) { return 765 - c.r - c.g - c.b; };
  for (double v = 0.2; v <= 1.0; v += 0.1) {
    EXPECT_GT(darkness(sequential_colour(v + 0.1, 1.1, 0.2)),
              darkness(sequential_colour(v, 1.1, 0.2)))
        << v;
  }
  EXPECT_EQ(sequential_colour(0.0, 1.1, 0.2).r, sequential_colour(0.2, 1.1, 0.2).r);  // clamped
  MapDef def;
  def.title = "force";
  def.x = {0, 1, 2};
  def.y = {0, 1};
  def.value = {0.2, 0.5, 1.1, 0.2, 0.5, kNaN};
  def.colours = MapColours::sequential;
  def.value_floor = 0.2;
  def.value_limit = 1.1;
  def.scale_bands = 3;
  def.scale_unit = "N";
  write_map_png(at("force.png"), def);
  EXPECT_NO_THROW(parse_xml(slurp(at("force.svg"))));
  const Image img = read_png(at("force.png"));
  // the stiffest cell, and the bands' swatches (0.2 - 0.5, 0.5 - 0.8, 0.8 - 1.1 N, each in
  // its middle's colour, which no cell has)
  int darkest = 0;
  std::vector<int> swatch(3, 0);
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const Rgb c{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
    darkest += near(c, sequential_colour(1.1, 1.1, 0.2), 1);
    for (int k = 0; k < 3; ++k)
      swatch[k] += near(c, sequential_colour(0.35 + 0.3 * k, 1.1, 0.2), 1);
  }
  EXPECT_GT(darkest, 1000);
  for (int k = 0; k < 3; ++k) EXPECT_GT(swatch[k], 20) << "band " << k;
}

// ---- files: atomic, errors name the path, an existing file survives a failure

std::string write_error(const std::function<void()>& write, const std::string& what) {
  try {
    write();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << what << " did not throw";
  return {};
}

TEST_F(PlotFiles, WritesPngAndSvgBesideIt) {
  EXPECT_EQ(svg_path_for("out/fig11_gravity_error.png"), "out/fig11_gravity_error.svg");
  PlotDef def = two_series();
  def.width = 300;
  def.height = 200;
  write_line_plot_png(at("plot.png"), def);
  const Image back = read_png(at("plot.png"));
  EXPECT_EQ(back.width, 300);
  EXPECT_EQ(back.height, 200);
  EXPECT_TRUE(back.rgb == render_line_plot(def).rgb);
  EXPECT_TRUE(fs::exists(at("plot.svg")));
  // nothing else is left in the folder (no temporaries)
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(PlotFiles, MissingFolderGivesAnErrorNamingThePath) {
  const std::string path = at("no/such/dir/plot.png");
  const std::string msg =
      write_error([&] { write_line_plot_png(path, two_series()); }, "write_line_plot_png");
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(PlotFiles, ParentIsARegularFileGivesAnErrorAndKeepsTheFile) {
  std::ofstream(at("file")) << "x";
  const std::string path = at("file/bars.png");
  const std::string msg =
      write_error([&] { write_bar_chart_png(path, three_points()); }, "write_bar_chart_png");
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOTDIR)), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("file")), "x");
}

TEST_F(PlotFiles, FailedPngWriteKeepsTheOldFiles) {
  // the temporary name is taken by a directory: fails even for root
  std::ofstream(at("p.png"), std::ios::binary) << "old good file";
  std::ofstream(at("p.svg"), std::ios::binary) << "old svg";
  fs::create_directory(at("p.png.tmp"));
  const std::string msg =
      write_error([&] { write_line_plot_png(at("p.png"), two_series()); }, "write_line_plot_png");
  EXPECT_NE(msg.find(at("p.png")), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("p.png")), "old good file");
  EXPECT_EQ(slurp(at("p.svg")), "old svg");
  EXPECT_TRUE(fs::is_directory(at("p.png.tmp"))) << "must not delete what it did not create";
}

TEST_F(PlotFiles, FailedSvgWriteNamesTheSvgAndLeavesNoTemporary) {
  // the SVG's name is taken by a folder with a file in it: the rename over it fails
  fs::create_directories(at("p.svg"));
  std::ofstream(at("p.svg/keep"), std::ios::binary) << "keep me";
  const std::string msg =
      write_error([&] { write_bar_chart_png(at("p.png"), three_points()); }, "write_bar_chart_png");
  EXPECT_NE(msg.find(at("p.svg")), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("p.svg/keep")), "keep me");
  for (const fs::directory_entry& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "p.png" || name == "p.svg") << "left behind: " << name;
  }
}

TEST_F(PlotFiles, FailedWriteOnAFullDiskKeepsTheOldFile) {
  // the temporary name points at /dev/full, so libpng's writes fail with ENOSPC
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  std::ofstream(at("p.png"), std::ios::binary) << "old good file";
  fs::create_symlink("/dev/full", at("p.png.tmp"));
  const std::string msg =
      write_error([&] { write_line_plot_png(at("p.png"), two_series()); }, "write_line_plot_png");
  EXPECT_NE(msg.find(at("p.png")), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOSPC)), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("p.png")), "old good file");
  EXPECT_FALSE(fs::exists(fs::symlink_status(at("p.png.tmp"))));
}

TEST_F(PlotFiles, MalformedImageIsRejected) {
  EXPECT_THROW(write_png(at("p.png"), Image{10, 10, std::vector<std::uint8_t>(5)}),
               std::invalid_argument);
  EXPECT_THROW(write_png(at("p.png"), Image{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(at("p.png")));
}

}  // namespace
}  // namespace hapto::lab::plot
