// capture_test.cpp: asynchronous readback, the PNG writer thread and MP4 assembly.
//
// Properties: frames read through the pixel-buffer ring equal a synchronous glReadPixels
// of the same frame, and come out in order, buffers - 1 pushes late; rows are top first;
// FrameWriter writes N numbered files that decode back to the N frames; a missing folder
// gives an error naming the path, not a crash; encode_mp4 without ffmpeg says so.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/core/png_file.hpp"
#include "hapto/render/frame_writer.hpp"
#include "hapto/render/video.hpp"
#include "render_test_scenes.hpp"

namespace hapto::render {
namespace {

namespace fs = std::filesystem;

// a fresh folder under the build tree for one test
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(HAPTO_BINARY_DIR) / "render-test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// a box that moves right frame by frame, so every frame differs
struct MovingBox {
  RenderModel model;
  MovingBox() : model(make_def()) {}
  static RenderModelDef make_def() {
    RenderModelDef def = testing::unlit_def();
    testing::add_box(def, Eigen::Vector3d::Zero(), 0.03, testing::kRed);
    return def;
  }
  static RenderSnapshot frame(int i) {
    RenderSnapshot s = testing::quiet_snapshot();
    s.object_poses = {Eigen::Isometry3d(Eigen::Translation3d(-0.1 + 0.02 * i, 0, 0.01 * i))};
    return s;
  }
};

// a small synthetic image whose pixels depend on i
image::Image pattern(int i, int w = 24, int h = 16) {
  image::Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w * h * 3))};
  for (std::size_t k = 0; k < img.rgb.size(); ++k)
    img.rgb[k] = static_cast<std::uint8_t>(k * 7 + i * 31);
  return img;
}

TEST(Image, RgbFromRgbaDropsAlphaAndFlipsBottomFirstRows) {
  // 1x2 RGBA, bottom row first: the bottom pixel (1,2,3) must end up in row 1
  const std::uint8_t rgba[] = {1, 2, 3, 255, 4, 5, 6, 255};
  const image::Image img = image::rgb_from_rgba(1, 2, rgba, image::RowOrder::bottom_first);
  EXPECT_EQ(img.at(0, 0), (image::Rgb{4, 5, 6}));
  EXPECT_EQ(img.at(0, 1), (image::Rgb{1, 2, 3}));
  EXPECT_EQ(image::rgb_from_rgba(1, 2, rgba, image::RowOrder::top_first).at(0, 0),
            (image::Rgb{1, 2, 3}));
}

TEST(FrameCapture, PixelBufferReadbackEqualsSynchronousReadInOrder) {
  // for 2 and 3 buffers: render 5 frames, read each synchronously too, push it; frames
  // come back buffers - 1 pushes late, in order, each equal to its synchronous read
  const auto context = testing::make_context();
  const MovingBox scene;
  for (int buffers : {2, 3}) {
    Renderer renderer(*context, scene.model, testing::small_def());
    FrameCapture capture(*context, renderer.width(), renderer.height(), {buffers});
    std::vector<image::Image> expected, got;
    for (int i = 0; i < 5; ++i) {
      renderer.render(MovingBox::frame(i));
      expected.push_back(read_frame(*context, renderer.target()));
      auto out = capture.push(renderer.target());
      EXPECT_EQ(out.has_value(), i >= buffers - 1) << "push " << i;
      if (out) got.push_back(std::move(*out));
    }
    EXPECT_EQ(capture.pending(), buffers - 1);
    while (auto out = capture.pop()) got.push_back(std::move(*out));
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_TRUE(got[i].rgb == expected[i].rgb) << "frame " << i << ", " << buffers << " buffers";
      if (i > 0) {
        EXPECT_TRUE(got[i].rgb != got[i - 1].rgb) << "frames should differ";
      }
    }
  }
}

TEST(FrameCapture, RowsAreTopFirst) {
  // a box high in the view (z = +0.1): red near the top of the image, not the bottom
  RenderModelDef def = testing::unlit_def();
  testing::add_box(def, Eigen::Vector3d(0, 0, 0.1), 0.03, testing::kRed);
  const auto context = testing::make_context();
  Renderer renderer(*context, RenderModel(def), testing::small_def());
  renderer.render(testing::quiet_snapshot());
  FrameCapture capture(*context, renderer.width(), renderer.height());
  capture.push(renderer.target());
  const auto img = capture.pop();
  ASSERT_TRUE(img.has_value());
  const auto p = project_to_pixel(def.cameras[0], img->width, img->height, {0, 0, 0.1});
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(p->y(), img->height / 2.0);
  EXPECT_TRUE(testing::close_to(img->at(int(p->x()), int(p->y())), testing::rgb(testing::kRed)));
}

TEST(FrameCapture, SizeMismatchIsRefused) {
  const auto context = testing::make_context();
  const MovingBox scene;
  Renderer renderer(*context, scene.model, testing::small_def());
  FrameCapture capture(*context, 64, 64);
  EXPECT_THROW(capture.push(renderer.target()), std::invalid_argument);
  EXPECT_THROW(FrameCapture(*context, 64, 64, {4}), std::invalid_argument);
}

TEST(FrameWriter, WritesNumberedFilesThatDecodeBackToTheFrames) {
  // expected: frame_000000.png .. frame_000006.png, each equal to the frame pushed
  const fs::path dir = scratch("writer");
  const int n = 7;
  {
    FrameWriter writer({.folder = dir.string(), .queue_capacity = 2});
    for (int i = 0; i < n; ++i) ASSERT_TRUE(writer.push(pattern(i)));
    writer.finish();
    EXPECT_EQ(writer.frames_written(), n);
    EXPECT_FALSE(writer.error().has_value());
  }
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", i);
    const image::Image back = image::read_png((dir / name).string());
    EXPECT_EQ(back.width, 24);
    EXPECT_TRUE(back.rgb == pattern(i).rgb) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "frame_000007.png"));
}

TEST(FrameWriter, RenderedFramesGoThroughTheWholeChain) {
  // renderer -> pixel buffers -> writer thread -> files; each file equals its frame
  const fs::path dir = scratch("chain");
  const auto context = testing::make_context();
  const MovingBox scene;
  Renderer renderer(*context, scene.model, testing::small_def());
  FrameCapture capture(*context, renderer.width(), renderer.height());
  std::vector<image::Image> frames;
  FrameWriter writer({.folder = dir.string(), .prefix = "shot_", .first_index = 10});
  for (int i = 0; i < 4; ++i) {
    renderer.render(MovingBox::frame(i));
    frames.push_back(read_frame(*context, renderer.target()));
    if (auto img = capture.push(renderer.target())) writer.push(std::move(*img));
  }
  while (auto img = capture.pop()) writer.push(std::move(*img));
  writer.finish();
  ASSERT_EQ(writer.frames_written(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(image::read_png(writer.path_for(10 + i)).rgb ==
                frames[static_cast<std::size_t>(i)].rgb);
  }
}

TEST(FrameWriter, AMissingFolderIsReportedWithThePathNotACrash) {
  // expected: no file, frames_written 0, error() names frame_000000.png's full path;
  // pushes after the failure are refused; finish() twice is fine
  const fs::path dir = fs::path(HAPTO_BINARY_DIR) / "render-test-output" / "no-such-folder";
  fs::remove_all(dir);
  FrameWriter writer({.folder = dir.string()});
  writer.push(pattern(0));
  writer.finish();
  writer.finish();
  ASSERT_TRUE(writer.error().has_value());
  EXPECT_NE(writer.error()->find((dir / "frame_000000.png").string()), std::string::npos)
      << *writer.error();
  EXPECT_EQ(writer.frames_written(), 0);
  EXPECT_FALSE(writer.push(pattern(1)));
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Video, WithoutFfmpegEncodeMp4SaysSo) {
  EXPECT_FALSE(ffmpeg_available("hapto-no-such-program"));
  try {
    encode_mp4({.ffmpeg = "hapto-no-such-program"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not found on PATH"), std::string::npos) << e.what();
  }
}

TEST(Video, FramesBecomeAnMp4WhereFfmpegExists) {
  if (!ffmpeg_available()) GTEST_SKIP() << "ffmpeg is not on the PATH";
  const fs::path dir = scratch("video");
  {
    FrameWriter writer({.folder = dir.string()});
    for (int i = 0; i < 10; ++i) writer.push(pattern(i, 64, 48));
  }
  const std::string out = (dir / "clip.mp4").string();
  encode_mp4({.folder = dir.string(), .fps = 10.0, .output = out});
  EXPECT_GT(fs::file_size(out), 0u);
}

}  // namespace
}  // namespace hapto::render
