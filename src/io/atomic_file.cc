#include "fwslam/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <system_error>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

std::string ErrnoText(int error) { return std::error_code(error, std::generic_category()).message(); }

/// Writes all of `size` bytes, retrying short writes; the errno on failure, else 0.
int WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += written;
    size -= static_cast<size_t>(written);
  }
  return 0;
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::initializer_list<ByteSpan> pieces) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowInputError(path, "cannot open for writing (" + ErrnoText(errno) + ")");
  int error = 0;
  for (const ByteSpan& piece : pieces) {
    if (error == 0) error = WriteAll(fd, static_cast<const uint8_t*>(piece.data), piece.size);
  }
  // fsync before the rename: after a power loss the name holds the whole file or the old one.
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    std::remove(temporary.c_str());
    ThrowInputError(path, "write failed (" + ErrnoText(error) + ")");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    std::remove(temporary.c_str());
    ThrowInputError(path, "cannot replace the file (" + ErrnoText(error) + ")");
  }
}

}  // namespace fwslam
