#pragma once
// Scheduling priority of the calling thread. With a live camera the threads
// that run at the camera's rate (tracking, the front-end) must come first; the
// background threads (local mapping, loop closing) take what the cores have
// left. Monocular tracking inserts a keyframe only while the mapper is idle,
// so a slower mapper means fewer keyframes, not a growing queue.

namespace fwslam {

/// Raises the calling thread's nice value by `increment` (0: unchanged; Linux
/// gives each thread its own nice value). Returns false where the system
/// refuses; the thread then runs at its old priority, which is only slower.
bool LowerCurrentThreadPriority(int increment);

}  // namespace fwslam
