#include "fwslam/io/binary_archive.h"

#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include "fwslam/io/atomic_file.h"

namespace fwslam {
namespace {

constexpr size_t kHeaderBytes = sizeof(FileMagic) + sizeof(uint32_t) + sizeof(uint64_t) + sizeof(uint32_t);

uint32_t Crc32(const uint8_t* data, size_t size) {
  return static_cast<uint32_t>(crc32_z(crc32_z(0L, Z_NULL, 0), data, size));
}

}  // namespace

void BinaryWriter::WriteFile(const std::string& path, const FileMagic& magic, uint32_t version) const {
  std::vector<uint8_t> header;
  header.reserve(kHeaderBytes);
  const auto append = [&header](const void* value, size_t bytes) {
    const auto* begin = static_cast<const uint8_t*>(value);
    header.insert(header.end(), begin, begin + bytes);
  };
  const uint64_t size = payload_.size();
  const uint32_t crc = Crc32(payload_.data(), payload_.size());
  append(magic.data(), magic.size());
  append(&version, sizeof(version));
  append(&size, sizeof(size));
  append(&crc, sizeof(crc));

  WriteFileAtomically(path, {ByteSpan{header.data(), header.size()}, ByteSpan{payload_.data(), payload_.size()}});
}

BinaryReader::BinaryReader(const std::string& path, const FileMagic& magic, uint32_t version,
                           const std::string& what)
    : path_(path) {
  std::error_code status;
  if (!std::filesystem::exists(path, status)) Fail("no such file");
  if (!std::filesystem::is_regular_file(path, status)) Fail("not a regular file");
  const uintmax_t file_size = std::filesystem::file_size(path, status);
  if (status) Fail("cannot read its size (" + status.message() + ")");
  if (file_size == 0) Fail("is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("cannot open for reading");

  FileMagic file_magic{};
  in.read(file_magic.data(), static_cast<std::streamsize>(file_magic.size()));
  if (!in || file_magic != magic) Fail("not " + what + " (wrong magic bytes)");
  uint32_t file_version = 0;
  uint64_t payload_size = 0;
  uint32_t crc = 0;
  in.read(reinterpret_cast<char*>(&file_version), sizeof(file_version));
  in.read(reinterpret_cast<char*>(&payload_size), sizeof(payload_size));
  in.read(reinterpret_cast<char*>(&crc), sizeof(crc));
  if (!in) Fail("truncated header");
  if (file_version != version) {
    Fail("format version " + std::to_string(file_version) + ", this build reads version " + std::to_string(version));
  }
  const uintmax_t available = file_size - kHeaderBytes;
  if (payload_size != available) {
    Fail(payload_size > available ? "truncated (" + std::to_string(available) + " of " +
                                        std::to_string(payload_size) + " payload bytes)"
                                  : "has " + std::to_string(available - payload_size) + " bytes after its payload");
  }
  payload_.resize(static_cast<size_t>(payload_size));
  in.read(reinterpret_cast<char*>(payload_.data()), static_cast<std::streamsize>(payload_.size()));
  if (!in) Fail("read failed");
  if (Crc32(payload_.data(), payload_.size()) != crc) Fail("checksum mismatch (the file is corrupt)");
}

size_t BinaryReader::GetCount(size_t element_size) {
  const uint64_t count = Get<uint64_t>();
  const size_t limit = element_size == 0 ? Remaining() : Remaining() / element_size;
  if (count > limit) {
    Fail("a count of " + std::to_string(count) + " exceeds the " + std::to_string(Remaining()) + " bytes left");
  }
  return static_cast<size_t>(count);
}

std::string BinaryReader::GetString() {
  const size_t length = GetCount(1);
  const auto* bytes = reinterpret_cast<const char*>(Take(length));
  return std::string(bytes, length);
}

void BinaryReader::ExpectEnd() const {
  if (Remaining() != 0) Fail(std::to_string(Remaining()) + " unread bytes at the end of the payload");
}

void BinaryReader::Fail(const std::string& what) const { ThrowInputError(path_, what); }

const uint8_t* BinaryReader::Take(size_t bytes) {
  if (bytes > Remaining()) Fail("ends early (wanted " + std::to_string(bytes) + " more bytes)");
  const uint8_t* at = payload_.data() + position_;
  position_ += bytes;
  return at;
}

}  // namespace fwslam
