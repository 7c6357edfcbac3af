// The binary formats' targets: the bow vocabulary and the atlas file, each
// read as the product reads it, and the repairs that let mutations get past
// their checksums (fuzz_targets.h).

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include <opencv2/core.hpp>

#include "bow/vocabulary.h"
#include "fuzz_targets.h"
#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/atlas.h"
#include "fwslam/place_recognition/orb_vocabulary.h"
#include "fwslam/slam/atlas_file.h"

namespace fwslam::fuzz {
namespace {

// bow's file layout (Thirdparty/bow/src/serialization.cc).
constexpr size_t kVocabularyHeaderBytes = 48;
constexpr size_t kVocabularyChecksumBytes = 8;
constexpr size_t kNodeCountOffset = 24;
constexpr size_t kWordCountOffset = 28;
constexpr size_t kPayloadSizeOffset = 40;
constexpr size_t kNodeRecordBytes = 34;
constexpr size_t kWordRecordBytes = 4;
// The atlas container (io/binary_archive.h): magic, version u32, payload size u64, CRC-32 u32.
constexpr char kAtlasMagic[8] = {'F', 'W', 'A', 'T', 'L', 'A', 'S', '\0'};
constexpr int kMaxDescriptorsTransformed = 8;

uint32_t GetU32(const std::string& bytes, size_t at) {
  uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[at + i])) << (8 * i);
  return value;
}

template <typename T>
void PutLittleEndian(std::string* bytes, size_t at, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) (*bytes)[at + i] = static_cast<char>((value >> (8 * i)) & 0xff);
}

template <typename T>
void AppendLittleEndian(std::string* bytes, T value) {
  bytes->append(sizeof(T), '\0');
  PutLittleEndian(bytes, bytes->size() - sizeof(T), value);
}

}  // namespace

std::string RepairVocabulary(const std::string& bytes) {
  if (bytes.size() < kVocabularyHeaderBytes + kVocabularyChecksumBytes) return bytes;
  std::string file = bytes.substr(0, bytes.size() - kVocabularyChecksumBytes);
  const size_t room = file.size() - kVocabularyHeaderBytes;
  const uint32_t nodes = std::min<uint64_t>(GetU32(file, kNodeCountOffset), room / kNodeRecordBytes);
  const uint32_t words =
      std::min<uint64_t>(GetU32(file, kWordCountOffset), (room - nodes * kNodeRecordBytes) / kWordRecordBytes);
  const uint64_t payload = uint64_t{nodes} * kNodeRecordBytes + uint64_t{words} * kWordRecordBytes;
  file.resize(kVocabularyHeaderBytes + payload);
  PutLittleEndian(&file, kNodeCountOffset, nodes);
  PutLittleEndian(&file, kWordCountOffset, words);
  PutLittleEndian(&file, kPayloadSizeOffset, payload);
  AppendLittleEndian(&file, bow::Vocabulary::FileChecksum(reinterpret_cast<const uint8_t*>(file.data()), file.size()));
  return file;
}

std::string WrapAtlasPayload(const std::string& bytes) {
  std::string file(kAtlasMagic, sizeof(kAtlasMagic));
  AppendLittleEndian(&file, kAtlasFileVersion);
  AppendLittleEndian(&file, static_cast<uint64_t>(bytes.size()));
  const auto crc = static_cast<uint32_t>(
      crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
  AppendLittleEndian(&file, crc);
  return file + bytes;
}

std::string ParseVocabulary(const std::string&, const std::string& file) {
  const std::shared_ptr<const OrbVocabulary> vocabulary = OrbVocabulary::Load(file);
  if (vocabulary->WordCount() == 0) return "a vocabulary without words";
  // Descend the tree with descriptors made of the file's own bytes, so the
  // fuzzer steers the walk too.
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  cv::Mat descriptors(kMaxDescriptorsTransformed, kDescriptorBytes, CV_8U, cv::Scalar(0));
  for (size_t i = 0; i < descriptors.total() && !bytes.empty(); ++i) {
    descriptors.data[i] = static_cast<uint8_t>(bytes[(i * 7) % bytes.size()]);
  }
  const BowFeatures bow = vocabulary->Compute(descriptors);
  for (const auto& [word, weight] : bow.bow) {
    if (word >= vocabulary->WordCount()) return "word " + std::to_string(word) + " beyond the vocabulary";
    if (!std::isfinite(weight)) return "a non-finite word weight in a BoW vector";
  }
  return "";
}

std::string ParseAtlas(const std::string&, const std::string& file) {
  const AtlasFileContents contents = ReadAtlasFile(file);
  // Restored as System::LoadAtlas restores it, its errors named alike.
  Atlas atlas;
  try {
    atlas.LoadMaps(contents.maps, contents.next_ids);
  } catch (const Error& error) {
    ThrowInputError(file, error.what());
  }
  if (atlas.NumMaps() != contents.maps.size() + 1) return "the Atlas does not hold the file's maps";
  return "";
}

}  // namespace fwslam::fuzz
