#pragma once
// A versioned, checksummed binary container and its bounded reader: the layer
// under the project's own binary formats (the atlas file, slam/atlas_file.h).
// Knows nothing of what it stores.
//
// File layout (little-endian, as x86 and ARM write it; the magic tells a
// big-endian reader it is not its file):
//   magic          8 bytes, the format's own (e.g. "FWATLAS\0")
//   version        u32
//   payload size   u64
//   payload crc32  u32 (zlib's CRC-32 of the payload)
//   payload        the writer's bytes
//
// The reader never trusts a size read from the file: every count is bounded
// by the bytes left before it allocates, every read checks the end, and any
// problem is one Error "<path>: <what is wrong>".

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "fwslam/core/error.h"

namespace fwslam {

using FileMagic = std::array<char, 8>;

/// Builds a payload in memory, then writes header + payload in one go.
class BinaryWriter {
 public:
  /// Appends a trivially copyable value as its bytes.
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "Put takes plain values");
    const auto* bytes = reinterpret_cast<const uint8_t*>(&value);
    payload_.insert(payload_.end(), bytes, bytes + sizeof(T));
  }
  /// Appends a count, then the elements' bytes.
  template <typename T>
  void PutArray(const T* values, size_t count) {
    static_assert(std::is_trivially_copyable_v<T>, "PutArray takes plain values");
    Put<uint64_t>(count);
    const auto* bytes = reinterpret_cast<const uint8_t*>(values);
    payload_.insert(payload_.end(), bytes, bytes + count * sizeof(T));
  }
  template <typename T>
  void PutVector(const std::vector<T>& values) {
    PutArray(values.data(), values.size());
  }
  void PutString(const std::string& text) { PutArray(text.data(), text.size()); }

  size_t PayloadSize() const { return payload_.size(); }

  /// Writes the file atomically (io/atomic_file.h): a failure leaves the
  /// previous file or none, never a truncated one. Throws
  /// Error("<path>: <problem>") when it cannot be written.
  void WriteFile(const std::string& path, const FileMagic& magic, uint32_t version) const;

 private:
  std::vector<uint8_t> payload_;
};

/// Reads back what BinaryWriter wrote; checks magic, version, size and checksum
/// on opening.
class BinaryReader {
 public:
  /// Throws Error("<path>: ...") for a missing or unreadable file, another
  /// magic ("not a <what> file"), a version other than `version`, a truncated
  /// file or a checksum mismatch.
  BinaryReader(const std::string& path, const FileMagic& magic, uint32_t version, const std::string& what);

  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>, "Get takes plain values");
    T value;
    std::memcpy(&value, Take(sizeof(T)), sizeof(T));
    return value;
  }
  /// A count written by PutArray, checked against the bytes left for
  /// elements of `element_size` bytes.
  size_t GetCount(size_t element_size);
  template <typename T>
  std::vector<T> GetVector() {
    static_assert(std::is_trivially_copyable_v<T>, "GetVector takes plain values");
    const size_t count = GetCount(sizeof(T));
    std::vector<T> values(count);
    if (count > 0) std::memcpy(values.data(), Take(count * sizeof(T)), count * sizeof(T));
    return values;
  }
  std::string GetString();
  /// The next `bytes` bytes of the payload (valid while the reader lives), for
  /// reading a block of records at once; throws when fewer are left.
  const uint8_t* GetBytes(size_t bytes) { return Take(bytes); }

  /// Bytes of the payload not read yet.
  size_t Remaining() const { return payload_.size() - position_; }
  /// Throws unless the whole payload was read (a longer payload is not ours).
  void ExpectEnd() const;
  /// Throws Error("<path>: <what>") — for problems the caller finds in the values.
  [[noreturn]] void Fail(const std::string& what) const;
  const std::string& Path() const { return path_; }

 private:
  const uint8_t* Take(size_t bytes);

  std::string path_;
  std::vector<uint8_t> payload_;
  size_t position_ = 0;
};

}  // namespace fwslam
