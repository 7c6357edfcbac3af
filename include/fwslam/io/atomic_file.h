#pragma once
// Whole-file writes that are never half-done: the bytes go to "<path>.tmp" in
// the same folder, are flushed to the disk (fsync), and the temporary file is
// renamed over `path`. A crash, a full disk or a signal during the write leaves
// the previous file or none, never a truncated one; on failure the temporary
// file is removed. Every output file of the project is written this way.

#include <cstddef>
#include <initializer_list>
#include <string>

namespace fwslam {

/// A piece of the file's bytes (not owned).
struct ByteSpan {
  const void* data = nullptr;
  size_t size = 0;
};

/// Writes the pieces one after the other as the file's content. Throws
/// Error("<path>: cannot open for writing (<reason>)"), Error("<path>: write
/// failed (<reason>)") or Error("<path>: cannot replace the file (<reason>)").
void WriteFileAtomically(const std::string& path, std::initializer_list<ByteSpan> pieces);
inline void WriteFileAtomically(const std::string& path, const std::string& text) {
  WriteFileAtomically(path, {ByteSpan{text.data(), text.size()}});
}

}  // namespace fwslam
