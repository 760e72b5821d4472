// input_files_test.cpp: hostile input files given to the real hapto program.
//
// Properties: a device (/dev/zero, /dev/urandom) or a FIFO (a writer waiting on it with a
// valid file, so that a program that opens it goes on) as a scene, a device model, a
// recording or a recording's scene is refused at once with exit 3 naming the path; a
// texture declaring a huge canvas, a PNG cut short after its header, and an asset whose
// material names a texture outside the asset root are refused by `scene check` and `run`
// with the scene's line, column and field (exit 3), and `run --no-frames` reads no texture
// at all; a scene key given twice or a second YAML document is refused located.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_hapto.hpp"
#include "tests/fifo_writer.hpp"
#include "tests/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using hapto_test::Result;
using hapto_test::run;

const std::string kSource = HAPTO_SOURCE_DIR;

fs::path fresh_dir(const std::string& name) {
  return hapto_test::fresh_scratch_dir("input_files_" + name);
}

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(InputFiles, DevicesAndFifosGivenToHaptoAreRefusedAtOnce) {
  const fs::path dir = fresh_dir("special");
  Result r = run("scene check /dev/zero");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("/dev/zero: the file is a character device, not a regular file"),
            std::string::npos)
      << r.out;
  r = run("device report --model /dev/urandom");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("/dev/urandom: the file is a character device"), std::string::npos) << r.out;
  r = run("run " + kSource +
          "/scenes/wall.yaml --device sim:/dev/zero --no-frames --duration 0.05" + " --out " +
          (dir / "out").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("/dev/zero: the file is a character device"), std::string::npos) << r.out;
  // the firmware emulator reads its model through the same check (built with the serial link)
  const std::string emulator = std::string(HAPTO_BINARY_DIR) + "/bin/hapto-emulator";
  if (fs::exists(emulator)) {
    r = hapto_test::run_shell(emulator + " --model /dev/zero 2>&1");
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find("/dev/zero: the file is a character device"), std::string::npos) << r.out;
  }
  {
    // a FIFO as the scene, with a valid scene waiting in it
    const hapto_test::FifoWriter fifo((dir / "scene.yaml").string(),
                                      read(kSource + "/scenes/wall.yaml"));
    r = run("scene check " + fifo.path());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find(fifo.path() + ": the file is a FIFO, not a regular file"),
              std::string::npos)
        << r.out;
  }
  {
    const hapto_test::FifoWriter fifo((dir / "run.rec").string(), "HAPTOREC");
    r = run("replay " + fifo.path());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_NE(r.out.find(fifo.path() + ": the recording is a FIFO"), std::string::npos) << r.out;
  }
  // a recording whose scene has become a device
  const std::string scene = write(dir / "wall.yaml", read(kSource + "/scenes/wall.yaml"));
  const std::string rec = (dir / "wall.rec").string();
  r = run("run " + scene + " --virtual-time --no-frames --duration 0.05 --record " + rec +
          " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.out;
  fs::remove(scene);
  fs::create_symlink("/dev/zero", scene);
  r = run("replay " + rec);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(scene + ": the file is a character device"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// the textured cube of assets/meshes in a scratch folder, with the textures of
// fuzz/corpus/fuzz_texture beside it, and a scene showing texture on it (its own when
// texture is empty)
fs::path textured_scene(const std::string& name, const std::string& texture) {
  const fs::path dir = fresh_dir(name);
  for (const char* f : {"textured_cube.obj", "textured_cube.mtl", "checker.png"}) {
    fs::copy_file(kSource + "/assets/meshes/" + f, dir / f);
  }
  for (const auto& f : fs::directory_iterator(kSource + "/fuzz/corpus/fuzz_texture")) {
    fs::copy_file(f.path(), dir / f.path().filename());
  }
  write(dir / "scene.yaml",
        "objects:\n  - name: cube\n    mesh: textured_cube.obj\n"
        "    scale: 0.1\n" +
            (texture.empty() ? "" : "    display: { texture: " + texture + " }\n"));
  return dir;
}

TEST(Textures, ACanvasBombIsRefusedFromItsHeaderBySceneCheckAndRun) {
  for (const char* name : {"bomb_28000x28000.png", "header_only_100000x100000.png"}) {
    const std::string png = name;
    const fs::path dir = textured_scene("bomb", png);
    const std::string scene = (dir / "scene.yaml").string();
    const std::string size = png.substr(png.rfind('_') + 1, png.size() - png.rfind('_') - 5);
    const std::string declares =
        "declares " + size.substr(0, size.find('x')) + " x " + size.substr(size.find('x') + 1);
    for (const std::string& command :
         {"scene check " + scene,
          "run " + scene + " --no-frames --duration 0.05 --out " + (dir / "out").string()}) {
      const Result r = run(command);
      EXPECT_EQ(r.status, 3) << command << "\n" << r.out;
      EXPECT_NE(r.out.find(scene + ":5:25: objects[0].display.texture: cube: display texture: "),
                std::string::npos)
          << r.out;
      EXPECT_NE(r.out.find(declares + " pixels: a texture has 1 to 8192 pixels a side"),
                std::string::npos)
          << r.out;
    }
    fs::remove_all(dir);
  }
}

TEST(Textures, AnAssetsOwnTextureIsCheckedAndStaysUnderTheAssetRoot) {
  // the cube's map_Kd turned into the bomb
  fs::path dir = textured_scene("own_bomb", "");
  std::string mtl = read((dir / "textured_cube.mtl").string());
  mtl.replace(mtl.find("checker.png"), 11, "bomb_28000x28000.png");
  write(dir / "textured_cube.mtl", mtl);
  std::string scene = (dir / "scene.yaml").string();
  Result r = run("scene check " + scene);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(scene + ":3:11: objects[0].mesh: cube: display texture: "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("declares 28000 x 28000 pixels"), std::string::npos) << r.out;
  fs::remove_all(dir);
  // ... and into a file outside the asset root
  dir = textured_scene("own_outside", "");
  mtl = read((dir / "textured_cube.mtl").string());
  mtl.replace(mtl.find("checker.png"), 11, "../outside.png");
  write(dir / "textured_cube.mtl", mtl);
  fs::copy_file(dir / "checker.png", dir.parent_path() / "outside.png",
                fs::copy_options::overwrite_existing);
  scene = (dir / "scene.yaml").string();
  r = run("scene check " + scene);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("outside.png', leaves the asset root"), std::string::npos) << r.out;
  fs::remove(dir.parent_path() / "outside.png");
  fs::remove_all(dir);
}

TEST(Textures, APngCutShortIsALocatedErrorAndNoFramesReadsNoTexture) {
  const fs::path dir = textured_scene("truncated", "truncated_4x4.png");
  const std::string scene = (dir / "scene.yaml").string();
  // its header is whole: check and a run without frames accept it (nothing decodes it)
  Result r = run("scene check " + scene);
  EXPECT_EQ(r.status, 0) << r.out;
  r = run("run " + scene + " --no-frames --duration 0.05 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 0) << r.out;
  // drawing it decodes it: refused at the field, not std::bad_alloc or a GL error
  r = run("capture " + scene + " --frames 1 --size 64x48 --out " + (dir / "frames").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(scene + ":5:25: objects[0].display.texture: cube: "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("truncated_4x4.png: cannot read the PNG: "), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(InputFiles, ASceneKeyGivenTwiceOrASecondDocumentIsRefused) {
  const fs::path dir = fresh_dir("yaml");
  const std::string wall = read(kSource + "/scenes/wall.yaml");
  const std::string twice = write(dir / "twice.yaml", wall + "name: other\n");
  Result r = run("scene check " + twice);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(twice + ":12:1: name: duplicate key 'name' (first at line 3)"),
            std::string::npos)
      << r.out;
  const std::string two = write(dir / "two.yaml", wall + "---\nname: other\n");
  r = run("scene check " + two);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(two + ":12:1: a second YAML document"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
