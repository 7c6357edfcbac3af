#include "fwslam/place_recognition/orb_vocabulary.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "bow/vocabulary.h"
#include "fwslam/core/error.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no fwslam::Error)";
}

TEST(OrbVocabulary, ProjectVocabularyLoads) {
  const auto vocabulary = test::ProjectVocabulary();
  EXPECT_EQ(vocabulary->Vocabulary().branching(), 10);
  EXPECT_EQ(vocabulary->Vocabulary().levels(), 5);
  EXPECT_GT(vocabulary->WordCount(), 10000u);
  EXPECT_EQ(vocabulary->Options().direct_index_level, 2);
}

TEST(OrbVocabulary, MissingFileGivesExactError) {
  EXPECT_EQ(ErrorOf([] { OrbVocabulary::Load("/nonexistent/dir/voc.bin"); }),
            "/nonexistent/dir/voc.bin: cannot open vocabulary file");
}

TEST(OrbVocabulary, TruncatedFileNamesTheFile) {
  const std::string source = std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin";
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/placerec_truncated_voc.bin";
  {
    std::ifstream in(source, std::ios::binary);
    std::string bytes(4096, '\0');
    in.read(&bytes[0], static_cast<std::streamsize>(bytes.size()));
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const std::string message = ErrorOf([&] { OrbVocabulary::Load(path); });
  EXPECT_EQ(message.rfind(path + ": truncated", 0), 0u) << message;
  std::remove(path.c_str());
}

TEST(OrbVocabulary, DirectIndexLevelBeyondTheTreeIsRejected) {
  const std::string path = std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin";
  OrbVocabularyOptions options;
  options.direct_index_level = 6;
  EXPECT_EQ(ErrorOf([&] { OrbVocabulary::Load(path, options); }),
            path + ": direct_index_level 6 exceeds the vocabulary's 5 levels");
  options.direct_index_level = 0;
  EXPECT_EQ(ErrorOf([&] { OrbVocabulary::Load(path, options); }),
            "OrbVocabularyOptions.direct_index_level: must be >= 1, got 0");
}

TEST(OrbVocabulary, ComputeMatchesBowAndIndexesEveryKeypoint) {
  const auto vocabulary = test::ProjectVocabulary();
  std::mt19937 rng(7);
  const Frame frame = test::MakeFrame(0, test::RandomFeatures(800, rng));
  const BowFeatures bow = vocabulary->Compute(frame.Features());
  EXPECT_EQ(bow.features.feature_count(), 800u);
  EXPECT_FALSE(bow.bow.empty());
  EXPECT_NEAR(bow::Score(bow.bow, bow.bow), 1.0, 1e-5);
  // Same result as calling bow directly.
  EXPECT_TRUE(bow.bow == vocabulary->Vocabulary().Transform(bow::DescriptorView{
                             frame.Features().Descriptors().ptr<uint8_t>(0), 800}));
  // Nodes of the direct index sit at the chosen depth.
  for (size_t i = 0; i < bow.features.size(); ++i) {
    EXPECT_LE(vocabulary->Vocabulary().NodeDepth(bow.features.node(i)), 2);
  }
  EXPECT_TRUE(vocabulary->Compute(cv::Mat()).bow.empty());
  EXPECT_EQ(ErrorOf([&] { vocabulary->Compute(cv::Mat(4, 16, CV_8U, cv::Scalar(0))); }),
            "OrbVocabulary::Compute: bow::ViewOf: descriptors must be CV_8UC1 with 32 columns");
}

// Measures what the SearchByBoW tests rely on: a descriptor with a few bits
// flipped mostly stays under the same direct-index node.
TEST(OrbVocabulary, PerturbedDescriptorsKeepTheirNode) {
  const auto vocabulary = test::ProjectVocabulary();
  std::mt19937 rng(11);
  const bow::Vocabulary& voc = vocabulary->Vocabulary();
  const std::vector<test::Feature> features = test::RandomFeatures(2000, rng, &voc, 8);
  const std::vector<test::Feature> perturbed = test::PerturbAll(features, 8, 0.f, rng);
  const std::vector<test::Feature> uniform = test::RandomFeatures(2000, rng);
  const std::vector<test::Feature> uniform_perturbed = test::PerturbAll(uniform, 8, 0.f, rng);
  int uniform_same_node = 0;
  for (size_t i = 0; i < uniform.size(); ++i) {
    uniform_same_node += voc.AncestorOfWord(voc.Quantize(uniform[i].descriptor.data()), 2) ==
                         voc.AncestorOfWord(voc.Quantize(uniform_perturbed[i].descriptor.data()), 2);
  }
  std::printf("uniform descriptors, 8 bits flipped: same level-2 node %.3f\n", uniform_same_node / 2000.0);
  int same_node = 0;
  int same_word = 0;
  for (size_t i = 0; i < features.size(); ++i) {
    const bow::WordId a = voc.Quantize(features[i].descriptor.data());
    const bow::WordId b = voc.Quantize(perturbed[i].descriptor.data());
    same_word += a == b;
    same_node += voc.AncestorOfWord(a, 2) == voc.AncestorOfWord(b, 2);
  }
  std::printf("word-centred descriptors, 8 bits flipped: same word %.3f, same level-2 node %.3f\n", same_word / 2000.0, same_node / 2000.0);
  EXPECT_GT(same_node, 2000 * 0.85);
  EXPECT_GT(same_word, 2000 * 0.75);
  // Why the helpers centre descriptors on words: uniform ones are ambiguous.
  EXPECT_LT(uniform_same_node, 2000 * 0.6);
}

}  // namespace
}  // namespace fwslam
