#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include "hapto/lab/plot.hpp"
#include "hapto/render/png_file.hpp"
#include "lab/src/font5x7.hpp"

namespace hapto::plot {

// readable failure messages for pixel comparisons
std::ostream& operator<<(std::ostream& os, const Rgb& c) {
  return os << "rgb(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ")";
}

namespace {

namespace fs = std::filesystem;

constexpr Rgb kRed{200, 30, 40};
constexpr Rgb kBlue{30, 60, 200};
constexpr Rgb kWhite{255, 255, 255};
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool dark(Rgb c) { return c.r < 128 && c.g < 128 && c.b < 128; }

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

// the red pixels along the row of y = -2 between x = 0 and x = 10
std::vector<bool> red_row(const PlotDef& def) {
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const int row = round_px(f.to_pixel(0, -2).y);
  std::vector<bool> red;
  for (int x = round_px(f.to_pixel(0, -2).x); x <= round_px(f.to_pixel(10, -2).x); ++x) {
    if (!f.legend.contains(x, row)) red.push_back(img.at(x, row) == kRed);
  }
  return red;
}

void expect_invalid(const PlotDef& def, const std::string& needle) {
  try {
    render_line_plot(def);
    ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

Image read_png(const std::string& path) {
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str())) throw std::runtime_error(im.message);
  im.format = PNG_FORMAT_RGB;
  Image out{static_cast<int>(im.width), static_cast<int>(im.height),
            std::vector<std::uint8_t>(PNG_IMAGE_SIZE(im))};
  if (!png_image_finish_read(&im, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&im);
    throw std::runtime_error(im.message);
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string write_error(const std::string& path, const Image& img) {
  try {
    write_png(path, img);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "write_png('" << path << "') did not throw";
  return {};
}

// ---- font and ticks

TEST(Font, GlyphsFitTheCell) {
  for (char c = font::kFirstChar; c <= font::kLastChar; ++c) {
    int bits = 0;
    for (int r = 0; r < font::kGlyphHeight; ++r) {
      EXPECT_EQ(font::glyph(c)[r] & ~0x1F, 0) << "glyph '" << c << "' wider than 5 columns";
      bits += font::glyph(c)[r];
    }
    EXPECT_EQ(bits == 0, c == ' ') << "glyph '" << c << "'";
  }
  EXPECT_EQ(font::glyph('\n'), font::glyph('?'));
  EXPECT_EQ(font::glyph(static_cast<char>(200)), font::glyph('?'));
}

TEST(Ticks, NiceStepRoundsUpTo125) {
  EXPECT_DOUBLE_EQ(nice_step(0.3), 0.5);
  EXPECT_DOUBLE_EQ(nice_step(0.11), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(1.0), 1.0);
  EXPECT_DOUBLE_EQ(nice_step(7.0), 10.0);
  EXPECT_DOUBLE_EQ(nice_step(4.2e-4), 5e-4);
  EXPECT_DOUBLE_EQ(nice_step(1.5e6), 2e6);
}

TEST(Ticks, NiceTicksAreMultiplesInsideTheRange) {
  const std::vector<double> t = nice_ticks(-0.33, 1.07, 0.2);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_DOUBLE_EQ(t.front(), -0.2);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_FALSE(std::signbit(t[1])) << "zero tick must not be -0";
  EXPECT_TRUE(nice_ticks(0, 1, 0).empty());
}

TEST(Ticks, FormatTick) {
  EXPECT_EQ(format_tick(-0.25, 0.05), "-0.25");
  EXPECT_EQ(format_tick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(format_tick(1500, 500), "1500");
  EXPECT_EQ(format_tick(1e-5, 1e-5), "1e-05");
  EXPECT_EQ(format_tick(2.5e-5, 5e-6), "2.5e-05");
  EXPECT_EQ(format_tick(2e6, 1e6), "2e+06");
}

// ---- rendering

TEST(Render, ImageHasRequestedSize) {
  PlotDef def = two_series();
  def.width = 640;
  def.height = 360;
  const Image img = render_line_plot(def);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 360);
  EXPECT_EQ(img.rgb.size(), 640u * 360u * 3u);
  EXPECT_THROW(img.at(640, 0), std::out_of_range);
}

TEST(Render, BackgroundIsWhite) {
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

TEST(Render, FlatSeriesLiesOnItsRow) {
  const PlotDef def = two_series();
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const std::vector<bool> red = red_row(def);
  ASSERT_GT(red.size(), 300u);
  for (std::size_t i = 0; i < red.size(); ++i) EXPECT_TRUE(red[i]) << "column " << i;
  // 2 px wide, not more
  const PixelPos mid = f.to_pixel(5, -2);
  EXPECT_NE(img.at(round_px(mid.x), round_px(mid.y) - 2), kRed);
  EXPECT_NE(img.at(round_px(mid.x), round_px(mid.y) + 3), kRed);
}

TEST(Render, DashedSeriesHasGaps) {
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

TEST(Render, NonFinitePointBreaksTheLine) {
  PlotDef def = two_series();
  def.series[0].y[5] = kNaN;  // x = 5
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const int row = round_px(f.to_pixel(0, -2).y);
  const int x4 = round_px(f.to_pixel(4, -2).x), x6 = round_px(f.to_pixel(6, -2).x);
  for (int x = x4 + 2; x < x6; ++x) EXPECT_NE(img.at(x, row), kRed) << "column " << x;
  EXPECT_EQ(img.at(x4 - 5, row), kRed);
  EXPECT_EQ(img.at(x6 + 5, row), kRed);
}

TEST(Render, HysteresisLoopCoversEveryVertex) {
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
    EXPECT_EQ(img.at(round_px(p.x), round_px(p.y)), kRed) << "vertex " << i;
  }
}

TEST(Render, TitleAndTickLabelsDrawText) {
  PlotDef def = two_series();
  const auto dark_in = [](const Image& img, Box b) {
    int n = 0;
    for (int y = b.top; y <= b.bottom; ++y)
      for (int x = b.left; x <= b.right; ++x) n += dark(img.at(x, y));
    return n;
  };
  const PlotFrame f = layout_plot(def);
  const Image img = render_line_plot(def);
  const Box title_band{0, 0, def.width - 1, f.title_bottom - 1};
  EXPECT_GT(dark_in(img, title_band), 30);
  EXPECT_GT(dark_in(img, {0, f.area.top, f.area.left - 6, f.area.bottom}), 30) << "y tick labels";
  EXPECT_GT(dark_in(img, {f.area.left, f.area.bottom + 6, f.area.right, def.height - 1}), 30);

  def.title.clear();
  def.y_label.clear();
  const PlotFrame g = layout_plot(def);
  EXPECT_EQ(dark_in(render_line_plot(def), {0, 0, def.width - 1, g.area.top - 5}), 0);
}

TEST(Render, LegendShowsEachLabelledSeries) {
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

TEST(Render, RangeIsPaddedAndZeroWidthExpanded) {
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

TEST(Render, SmallestAndLargeTextImagesRender) {
  PlotDef def = two_series();
  def.width = def.height = 100;
  EXPECT_NO_THROW(render_line_plot(def));
  def.width = 1600;
  def.height = 1000;
  EXPECT_EQ(layout_plot(def).text_scale, 2);
  EXPECT_NO_THROW(render_line_plot(def));
}

TEST(Render, InvalidInputThrows) {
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

  def = two_series();
  def.text_scale = 9;
  expect_invalid(def, "text_scale");
  def.text_scale = 8;
  def.width = def.height = 100;
  expect_invalid(def, "too small");
}

// ---- png output

class PngTest : public ::testing::Test {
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

TEST_F(PngTest, RoundTripIsExact) {
  const Image img = render_line_plot(two_series(true));
  write_png(at("plot.png"), img);
  const Image back = read_png(at("plot.png"));
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_TRUE(back.rgb == img.rgb);
  EXPECT_FALSE(fs::exists(at("plot.png.tmp")));
}

TEST_F(PngTest, ReplacesAnExistingFile) {
  Image a{120, 80, std::vector<std::uint8_t>(120 * 80 * 3, 7)};
  Image b{3, 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 255}};
  write_png(at("p.png"), a);
  write_png(at("p.png"), b);
  const Image back = read_png(at("p.png"));
  EXPECT_EQ(back.width, 3);
  EXPECT_TRUE(back.rgb == b.rgb);
}

TEST_F(PngTest, WriteLinePlotPng) {
  PlotDef def = two_series();
  def.width = 300;
  def.height = 200;
  write_line_plot_png(at("plot.png"), def);
  const Image back = read_png(at("plot.png"));
  EXPECT_TRUE(back.rgb == render_line_plot(def).rgb);
}

TEST_F(PngTest, MissingDirectoryThrowsNamingThePath) {
  const std::string path = at("no/such/dir/plot.png");
  const std::string msg = write_error(path, render_line_plot(two_series()));
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(PngTest, ParentIsARegularFileThrows) {
  std::ofstream(at("file")) << "x";
  const std::string path = at("file/plot.png");
  const std::string msg = write_error(path, render_line_plot(two_series()));
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOTDIR)), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("file")), "x");
}

TEST_F(PngTest, FailedOpenKeepsTheOldFile) {
  // the temporary name is taken by a directory: fails even for root
  std::ofstream(at("p.png"), std::ios::binary) << "old good file";
  fs::create_directory(at("p.png.tmp"));
  const std::string msg = write_error(at("p.png"), render_line_plot(two_series()));
  EXPECT_NE(msg.find(at("p.png")), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("p.png")), "old good file");
  EXPECT_TRUE(fs::is_directory(at("p.png.tmp"))) << "must not delete what it did not create";
}

TEST_F(PngTest, FailedWriteKeepsTheOldFileAndRemovesTheTemp) {
  // the temporary name points at /dev/full, so libpng's writes fail with ENOSPC
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  std::ofstream(at("p.png"), std::ios::binary) << "old good file";
  fs::create_symlink("/dev/full", at("p.png.tmp"));
  const std::string msg = write_error(at("p.png"), render_line_plot(two_series()));
  EXPECT_NE(msg.find(at("p.png")), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOSPC)), std::string::npos) << msg;
  EXPECT_EQ(slurp(at("p.png")), "old good file");
  EXPECT_FALSE(fs::exists(fs::symlink_status(at("p.png.tmp"))));
}

TEST_F(PngTest, MalformedImageIsRejected) {
  EXPECT_THROW(write_png(at("p.png"), Image{10, 10, std::vector<std::uint8_t>(5)}),
               std::invalid_argument);
  EXPECT_THROW(write_png(at("p.png"), Image{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(at("p.png")));
}

}  // namespace
}  // namespace hapto::plot
