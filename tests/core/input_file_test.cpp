// input_file_test.cpp: what hapto accepts as an input file, and as YAML.
//
// Properties: a device (/dev/zero, /dev/urandom), a FIFO (with a writer waiting, so that
// opening it would read a valid file), a folder and a file beyond the size limit are refused
// naming the path, without blocking and without reading them; a regular file within the
// limit reads whole. A key given twice in any map of a YAML file (scenes and device models
// go through MapReader::from_text) is refused at the second, with the first's line; so is
// a second YAML document, and the input on which yaml-cpp's LoadAll never returned is
// refused at once.
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "tests/fifo_writer.hpp"

namespace hapto {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() /
                       ("hapto_input_file_test_" + std::to_string(static_cast<long>(getpid())));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// the message of the InputError read_text_file throws ("" when it reads)
std::string refusal(const std::string& path) {
  try {
    read_text_file(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  return "";
}

std::string yaml_refusal(const std::string& text) {
  try {
    MapReader::from_text(text, "x.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFiles, DevicesFifosFoldersAndHugeFilesAreRefusedNamingThePath) {
  EXPECT_EQ(refusal("/dev/zero"), "/dev/zero: the file is a character device, not a regular file");
  EXPECT_EQ(refusal("/dev/urandom"),
            "/dev/urandom: the file is a character device, not a regular file");
  {
    const hapto_test::FifoWriter fifo((scratch_dir() / "scene.yaml").string(), "a: 1\n");
    EXPECT_EQ(refusal(fifo.path()), fifo.path() + ": the file is a FIFO, not a regular file");
  }
  EXPECT_EQ(refusal(scratch_dir().string()),
            scratch_dir().string() + ": the file is a folder, not a regular file");
  // one byte beyond the limit (a sparse file: nothing is written)
  const std::string big = (scratch_dir() / "big.yaml").string();
  std::ofstream(big).close();
  fs::resize_file(big, kMaxTextFileBytes + 1);
  EXPECT_EQ(refusal(big), big + ": the file has " + std::to_string(kMaxTextFileBytes + 1) +
                              " bytes, more than the limit of " +
                              std::to_string(kMaxTextFileBytes));
  // at the limit it reads whole
  fs::resize_file(big, kMaxTextFileBytes);
  EXPECT_EQ(read_text_file(big).size(), kMaxTextFileBytes);
  EXPECT_NE(refusal((scratch_dir() / "missing.yaml").string()).find("No such file"),
            std::string::npos);
  fs::remove_all(scratch_dir());
}

TEST(YamlInput, AKeyGivenTwiceIsRefusedAtTheSecond) {
  EXPECT_EQ(yaml_refusal("a: 1\nb: 2\na: 3\n"),
            "x.yaml:3:1: a: duplicate key 'a' (first at line 1)");
  // nested maps, and maps inside lists, with their dotted path
  EXPECT_EQ(yaml_refusal("geometry:\n  a_m: 0.1\n  b_m: 0.2\n  a_m: 0.3\n"),
            "x.yaml:4:3: geometry.a_m: duplicate key 'a_m' (first at line 2)");
  EXPECT_EQ(yaml_refusal("objects:\n  - name: x\n    mesh: a.obj\n    name: y\n"),
            "x.yaml:4:5: objects[0].name: duplicate key 'name' (first at line 2)");
  EXPECT_EQ(yaml_refusal("display: { colour: [1, 0, 0], colour: [0, 1, 0] }\n"),
            "x.yaml:1:31: display.colour: duplicate key 'colour' (first at line 1)");
  // the same key in two maps is not a duplicate
  EXPECT_EQ(yaml_refusal("a: { x: 1 }\nb: { x: 2 }\n"), "");
}

TEST(YamlInput, ASecondDocumentIsRefused) {
  EXPECT_EQ(yaml_refusal("a: 1\n---\na: 2\n"),
            "x.yaml:2:1: a second YAML document: the file must hold one");
  // found by fuzz_scene: yaml-cpp's LoadAll never returned on this (a stray '}' after the
  // first document), filling memory; the parser is asked for two documents only
  const std::string endless = read_text_file(
      std::string(HAPTO_SOURCE_DIR) + "/fuzz/corpus/fuzz_scene/regress_loadall_endless.yaml");
  EXPECT_NE(yaml_refusal(endless), "");
  // one document, with its start and end markers, reads
  EXPECT_EQ(yaml_refusal("---\na: 1\n...\n"), "");
}

}  // namespace
}  // namespace hapto
