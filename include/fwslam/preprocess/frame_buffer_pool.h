#pragma once
// Copies of incoming frames in recycled buffers. A fresh frame-sized buffer
// per frame costs page faults on first touch: measured at 1080p (6 MB BGR) on
// the 2-core benchmark machine, cv::Mat::clone took 8-13 ms per frame, a copy
// into a recycled buffer 1 ms.
//
// A buffer is reused once every cv::Mat that shared it has been released
// (its reference count is back to the pool's own); the count is read with
// acquire ordering, so the last user's release happens before the reuse.
// One thread calls Copy; the copies may be released in any thread.

#include <vector>

#include <opencv2/core.hpp>

namespace fwslam {

class FrameBufferPool {
 public:
  /// `max_buffers`: buffers kept at most; when all are in use, Copy clones.
  explicit FrameBufferPool(size_t max_buffers) : max_buffers_(max_buffers) {}

  /// A copy of `image` (continuous, same size and type) that no other holder
  /// of a pool buffer sees.
  cv::Mat Copy(const cv::Mat& image);

  size_t NumBuffers() const { return buffers_.size(); }

 private:
  size_t max_buffers_;
  std::vector<cv::Mat> buffers_;  ///< Each holds one reference of its buffer.
};

}  // namespace fwslam
