#pragma once
// Names the calling thread (Linux: up to 15 characters), so top -H, perf and
// gdb show which pipeline stage a thread is.

#include <string>

namespace fwslam {

/// Sets the calling thread's name; longer names are cut to 15 characters.
void NameCurrentThread(const std::string& name);

}  // namespace fwslam
