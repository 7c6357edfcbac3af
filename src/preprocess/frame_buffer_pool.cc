#include "fwslam/preprocess/frame_buffer_pool.h"

namespace fwslam {
namespace {

/// True when `buffer` is referenced by the pool alone.
bool Unshared(const cv::Mat& buffer) {
  return buffer.u != nullptr && __atomic_load_n(&buffer.u->refcount, __ATOMIC_ACQUIRE) == 1;
}

}  // namespace

cv::Mat FrameBufferPool::Copy(const cv::Mat& image) {
  for (cv::Mat& buffer : buffers_) {
    if (buffer.size() != image.size() || buffer.type() != image.type() || !Unshared(buffer)) continue;
    image.copyTo(buffer);
    return buffer;
  }
  cv::Mat copy = image.clone();
  if (buffers_.size() < max_buffers_) {
    buffers_.push_back(copy);
  } else {
    // A buffer of another size (the input changed) makes room; in-use ones stay.
    for (cv::Mat& buffer : buffers_) {
      if ((buffer.size() != image.size() || buffer.type() != image.type()) && Unshared(buffer)) {
        buffer = copy;
        break;
      }
    }
  }
  return copy;
}

}  // namespace fwslam
