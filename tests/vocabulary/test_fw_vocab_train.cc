// fw_vocab_train end to end: recursion, sorting and de-duplication of the
// image list, reproducible output, one-line errors with a non-zero exit.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "bow/vocabulary.h"
#include "synthetic_descriptors.h"

namespace {

namespace fs = std::filesystem;

const fs::path kWork = fs::path(FWSLAM_TEST_DATA_DIR) / "fw_vocab_train";

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs the tool with `args`; returns its exit status, stderr in *err.
int RunTool(const std::string& args, std::string* err) {
  const fs::path err_file = kWork / "stderr.txt";
  const std::string command = std::string(FWSLAM_BIN_DIR) + "/fw_vocab_train " + args + " 2> " + err_file.string();
  const int status = std::system(command.c_str());
  *err = ReadText(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class VocabTrainTool : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(kWork);
    // 6 textures in nested folders, plus a symbolic link to one of them and a
    // file that is not an image: the tool must see exactly 6 images.
    for (int i = 0; i < 6; ++i) {
      const fs::path dir = kWork / "images" / (i < 3 ? "a" : "b/c");
      fs::create_directories(dir);
      cv::imwrite((dir / ("t" + std::to_string(i) + ".png")).string(), bow_test::ProceduralTexture(700 + i));
    }
    fs::create_symlink(kWork / "images/a/t0.png", kWork / "images/b/link.png");
    std::ofstream(kWork / "images/notes.txt") << "not an image\n";
  }
};

TEST_F(VocabTrainTool, TrainsReproduciblyOnTheImagesUnderTheFolders) {
  const std::string common = (kWork / "images").string() + " --k 6 --levels 3 --features 400 --seed 3";
  std::string err;
  ASSERT_EQ(RunTool(common + " --out " + (kWork / "one.bin").string(), &err), 0) << err;
  EXPECT_NE(err.find("fw_vocab_train: 6 images, "), std::string::npos) << err;
  ASSERT_EQ(RunTool(common + " --out " + (kWork / "two.bin").string(), &err), 0) << err;
  EXPECT_EQ(ReadText(kWork / "one.bin"), ReadText(kWork / "two.bin"));

  // The same images in another place train the same file.
  const fs::path moved = kWork / "elsewhere/deeper/images";
  fs::create_directories(moved);
  fs::copy(kWork / "images", moved, fs::copy_options::recursive | fs::copy_options::skip_symlinks);
  ASSERT_EQ(RunTool(moved.string() + " --k 6 --levels 3 --features 400 --seed 3 --out " +
                        (kWork / "moved.bin").string(), &err), 0) << err;
  EXPECT_EQ(ReadText(kWork / "one.bin"), ReadText(kWork / "moved.bin"));

  const bow::Vocabulary vocabulary = bow::Vocabulary::Load((kWork / "one.bin").string());
  EXPECT_EQ(vocabulary.training_images(), 6u);
  EXPECT_EQ(vocabulary.branching(), 6);
  EXPECT_EQ(vocabulary.levels(), 3);
  EXPECT_GT(vocabulary.word_count(), 150u);

  // --max-images keeps the first images in sorted order: a/t0.png, a/t1.png.
  ASSERT_EQ(RunTool(common + " --max-images 2 --out " + (kWork / "two_images.bin").string(), &err), 0) << err;
  EXPECT_EQ(bow::Vocabulary::Load((kWork / "two_images.bin").string()).training_images(), 2u);
  ASSERT_EQ(RunTool((kWork / "images/a/t0.png").string() + " " + (kWork / "images/a/t1.png").string() +
                        " --k 6 --levels 3 --features 400 --seed 3 --out " + (kWork / "files.bin").string(),
                    &err), 0) << err;
  EXPECT_EQ(ReadText(kWork / "two_images.bin"), ReadText(kWork / "files.bin"));
}

TEST_F(VocabTrainTool, BadArgumentsFailWithOneLine) {
  std::string err;
  EXPECT_EQ(RunTool((kWork / "images").string() + " --out x.bin --k 1", &err), 1);
  EXPECT_EQ(err, "fw_vocab_train: --k: 1 is outside [2, 255]\n");
  EXPECT_EQ(RunTool((kWork / "images").string() + " --out x.bin --levels two", &err), 1);
  EXPECT_EQ(err, "fw_vocab_train: --levels: not an integer: 'two'\n");
  EXPECT_EQ(RunTool((kWork / "missing").string() + " --out x.bin", &err), 1);
  EXPECT_EQ(err, "fw_vocab_train: " + (kWork / "missing").string() + ": no such file or directory\n");
  EXPECT_EQ(RunTool((kWork / "images/a").string() + " --max-images 1 --out x.bin", &err), 1);
  EXPECT_EQ(err, "fw_vocab_train: need at least 2 images, found 1\n");
  EXPECT_EQ(RunTool((kWork / "images").string(), &err), 1);
  EXPECT_EQ(err.rfind("fw_vocab_train: usage: fw_vocab_train IMAGE_DIR... --out FILE", 0), 0u) << err;
}

}  // namespace
