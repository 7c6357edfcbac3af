#include "fwslam/slam/loop_closing.h"

namespace fwslam {

LoopClosing::LoopClosing(bool threaded, size_t queue_capacity) : queue_(queue_capacity) {
  if (threaded) thread_ = std::thread([this] { Run(); });
}

LoopClosing::~LoopClosing() { Shutdown(); }

void LoopClosing::InsertKeyFrame(MappedKeyFrame keyframe) {
  if (thread_.joinable()) {
    queue_.Push(std::move(keyframe));
  } else {
    ProcessOne(keyframe);
  }
}

void LoopClosing::ProcessOne(const MappedKeyFrame& /*keyframe*/) {
  // Loop detection and correction come with the loop-closing issue.
  processed_.fetch_add(1);
}

void LoopClosing::Shutdown() {
  queue_.Stop();
  if (thread_.joinable()) thread_.join();
}

void LoopClosing::Run() {
  while (std::optional<MappedKeyFrame> keyframe = queue_.Pop()) ProcessOne(*keyframe);
}

}  // namespace fwslam
