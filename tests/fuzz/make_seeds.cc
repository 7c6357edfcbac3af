// fuzz_make_seeds OUT_DIR: writes the binary seeds of the fuzz corpus (the
// text seeds are written by hand): small valid vocabularies and atlas files
// and their near-misses, into OUT_DIR/<target>/. Deterministic (fixed seeds),
// so the committed files can be made again:
//   build/bin/fuzz_make_seeds tests/fuzz/corpus

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "bow/vocabulary.h"
#include "fuzz_targets.h"
#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/feature_set.h"
#include "fwslam/slam/atlas_file.h"

namespace {

namespace fs = std::filesystem;
using namespace fwslam;

constexpr size_t kAtlasHeaderBytes = 24;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw Error(path.string() + ": cannot write");
}

/// A vocabulary of k = 3, L = 2 trained on random descriptors of 4 "images".
std::string TinyVocabulary(const fs::path& scratch, int branching, int levels) {
  std::mt19937 rng(7);
  std::vector<std::vector<uint8_t>> images(4);
  for (std::vector<uint8_t>& image : images) {
    image.resize(12 * kDescriptorBytes);
    for (uint8_t& byte : image) byte = static_cast<uint8_t>(rng());
  }
  std::vector<bow::DescriptorView> views;
  for (const std::vector<uint8_t>& image : images) views.push_back({image.data(), image.size() / kDescriptorBytes});
  bow::TrainingOptions options;
  options.branching = branching;
  options.levels = levels;
  const fs::path file = scratch / "tiny.bin";
  bow::Vocabulary::Train(views, options).Save(file.string());
  return ReadBytes(file);
}

/// Keypoints on a grid with random descriptors.
std::shared_ptr<const FeatureSet> Features(int count, std::mt19937& rng) {
  FrameFeatures features;
  features.pyramid = ScalePyramid::Make(2, 1.2);
  features.descriptors = cv::Mat(count, kDescriptorBytes, CV_8U);
  for (int i = 0; i < count; ++i) {
    cv::KeyPoint keypoint(static_cast<float>(40 + 50 * i), static_cast<float>(30 + 20 * i), 31.f, 10.f * i);
    keypoint.octave = i % 2;
    features.keypoints.push_back(keypoint);
    for (int b = 0; b < kDescriptorBytes; ++b) features.descriptors.at<uint8_t>(i, b) = static_cast<uint8_t>(rng());
  }
  PinholeIntrinsics K;
  K.fx = K.fy = 500;
  K.cx = 320;
  K.cy = 180;
  return std::make_shared<const FeatureSet>(std::move(features), K, 640, 360);
}

/// A map of two keyframes seeing two points, with every kind of graph record.
MapData TwoKeyFrameMap(uint64_t map_id, uint64_t first_id, std::mt19937& rng) {
  MapData map;
  map.id = MapId(map_id);
  for (uint64_t k = 0; k < 2; ++k) {
    KeyFrameData keyframe;
    keyframe.id = KeyFrameId(first_id + k);
    keyframe.source_frame_id = FrameId(10 * k);
    keyframe.timestamp = 0.5 * static_cast<double>(k);
    keyframe.features = Features(4, rng);
    keyframe.T_c_w.translation() = Vec3(-0.5 * static_cast<double>(k), 0, 0);
    map.keyframes.push_back(keyframe);
  }
  map.root = map.keyframes[0].id;
  for (uint64_t p = 0; p < 2; ++p) {
    MapPointData point;
    point.id = MapPointId(100 * map_id + p);
    point.first_keyframe_id = map.keyframes[0].id;
    point.position_w = Vec3(0.2 * static_cast<double>(p), 0.1, 5.0);
    point.normal = Vec3(0, 0, -1);
    point.min_distance = 1.0;
    point.max_distance = 20.0;
    point.descriptor.emplace();
    point.descriptor->fill(static_cast<uint8_t>(p));
    point.reference_keyframe = map.keyframes[0].id;
    map.points.push_back(point);
    for (const KeyFrameData& keyframe : map.keyframes) map.observations.push_back({keyframe.id, p, point.id});
  }
  map.covisibility = {{map.keyframes[0].id, map.keyframes[1].id, 2}, {map.keyframes[1].id, map.keyframes[0].id, 2}};
  map.spanning_tree = {{map.keyframes[1].id, map.keyframes[0].id}};
  map.loop_edges = {{map.keyframes[1].id, map.keyframes[0].id}};
  ErasedKeyFrame erased;
  erased.id = KeyFrameId(first_id + 2);
  erased.parent = map.keyframes[1].id;
  map.erased_keyframes.push_back(erased);
  return map;
}

std::string AtlasBytes(const fs::path& scratch, const AtlasFileContents& contents) {
  const fs::path file = scratch / "seed.atlas";
  WriteAtlasFile(file.string(), contents);
  return ReadBytes(file);
}

void WriteVocabularySeeds(const fs::path& out, const fs::path& scratch) {
  const std::string valid = TinyVocabulary(scratch, 3, 2);
  const std::string ragged = TinyVocabulary(scratch, 5, 3);
  for (const char* target : {"vocabulary", "vocabulary_tree"}) {
    WriteBytes(out / target / "valid_k3_l2.bin", valid);
    WriteBytes(out / target / "valid_k5_l3.bin", ragged);
    WriteBytes(out / target / "truncated.bin", valid.substr(0, valid.size() / 2));
    std::string bad = valid;
    bad[16] = 1;  // k = 1.
    WriteBytes(out / target / "branching_one.bin", fuzz::RepairVocabulary(bad));
    bad = valid;
    bad[48] = 9;  // The root's child count, above k.
    WriteBytes(out / target / "too_many_children.bin", fuzz::RepairVocabulary(bad));
  }
  std::string bad = valid;
  bad[60] ^= 0x40;
  WriteBytes(out / "vocabulary" / "checksum_mismatch.bin", bad);
  WriteBytes(out / "vocabulary" / "bad_magic.bin", "FWBOWVOX" + valid.substr(8));
}

void WriteAtlasSeeds(const fs::path& out, const fs::path& scratch) {
  std::mt19937 rng(3);
  AtlasFileContents one;
  one.maps.push_back(TwoKeyFrameMap(0, 0, rng));
  one.active_map = MapId(0);
  one.next_ids.keyframe = 3;
  one.next_ids.map_point = 2;
  one.next_ids.map = 1;
  AtlasFileContents two = one;
  two.maps.push_back(TwoKeyFrameMap(1, 10, rng));
  two.next_ids.keyframe = 13;
  two.next_ids.map_point = 102;
  two.next_ids.map = 2;
  two.active_map = MapId(1);
  const AtlasFileContents none;
  AtlasFileContents cycle = one;
  cycle.maps[0].spanning_tree.push_back({cycle.maps[0].keyframes[0].id, cycle.maps[0].keyframes[1].id});
  cycle.maps[0].root.reset();
  AtlasFileContents bad_index = one;
  bad_index.maps[0].observations[0].index = 4;

  const std::vector<std::pair<std::string, const AtlasFileContents*>> files = {
      {"valid_one_map", &one}, {"valid_two_maps", &two}, {"valid_no_map", &none},
      {"spanning_tree_cycle", &cycle}, {"keypoint_out_of_range", &bad_index}};
  for (const auto& [name, contents] : files) {
    const std::string bytes = AtlasBytes(scratch, *contents);
    WriteBytes(out / "atlas" / (name + ".atlas"), bytes);
    WriteBytes(out / "atlas_payload" / (name + ".payload"), bytes.substr(kAtlasHeaderBytes));
  }
  const std::string valid = AtlasBytes(scratch, one);
  WriteBytes(out / "atlas" / "truncated.atlas", valid.substr(0, valid.size() - 40));
  std::string flipped = valid;
  flipped[valid.size() / 2] ^= 0x10;
  WriteBytes(out / "atlas" / "checksum_mismatch.atlas", flipped);
  WriteBytes(out / "atlas_payload" / "truncated.payload", valid.substr(kAtlasHeaderBytes, 200));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR\n");
    return 2;
  }
  try {
    const fs::path out(argv[1]);
    const fs::path scratch = fs::temp_directory_path() / "fwslam_fuzz_make_seeds";
    fs::create_directories(scratch);
    WriteVocabularySeeds(out, scratch);
    WriteAtlasSeeds(out, scratch);
    fs::remove_all(scratch);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
