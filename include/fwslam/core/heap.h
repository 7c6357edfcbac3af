#pragma once
// Process-wide heap policy for camera-rate executables.

namespace fwslam {

/// Keeps freed large blocks in the process heap (glibc mallopt) instead of
/// handing them back to the kernel: with glibc's defaults every frame's
/// multi-megabyte buffers are unmapped when freed and come back as page
/// faults, about a third of the tracking thread's CPU time at 1920x1080.
/// Call once at the start of main; a no-op where glibc is not the allocator.
void KeepFreedHeapMemory();

}  // namespace fwslam
