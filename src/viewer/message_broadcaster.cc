#include "fwslam/viewer/message_broadcaster.h"

#include "fwslam/core/error.h"

namespace fwslam {

MessageBroadcaster::MessageBroadcaster(size_t channels) : latest_(channels), versions_(channels, 0) {}

void MessageBroadcaster::Publish(size_t channel, std::string message) {
  if (channel >= latest_.size()) throw Error("MessageBroadcaster::Publish: no channel " + std::to_string(channel));
  // Allocated outside the lock; the old message is freed outside it too (by
  // its last reader, or here after the swap).
  Message fresh = std::make_shared<const std::string>(std::move(message));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_[channel].swap(fresh);
    ++versions_[channel];
  }
  changed_.notify_all();
}

std::vector<MessageBroadcaster::Message> MessageBroadcaster::WaitNewer(Cursor& cursor,
                                                                       std::chrono::milliseconds timeout) {
  std::vector<Message> messages;
  std::unique_lock<std::mutex> lock(mutex_);
  cursor.seen.resize(versions_.size(), 0);
  const auto has_newer = [&] {
    for (size_t c = 0; c < versions_.size(); ++c) {
      if (versions_[c] > cursor.seen[c]) return true;
    }
    return false;
  };
  changed_.wait_for(lock, timeout, [&] { return stopped_ || has_newer(); });
  if (stopped_) return messages;
  for (size_t c = 0; c < versions_.size(); ++c) {
    if (versions_[c] <= cursor.seen[c]) continue;
    cursor.seen[c] = versions_[c];
    messages.push_back(latest_[c]);
  }
  return messages;
}

void MessageBroadcaster::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  changed_.notify_all();
}

bool MessageBroadcaster::Stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

bool MessageBroadcaster::WaitForNoReaders(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return readers_ == 0; });
}

MessageBroadcaster::Reader::Reader(MessageBroadcaster& broadcaster) : broadcaster_(broadcaster) {
  std::lock_guard<std::mutex> lock(broadcaster_.mutex_);
  ++broadcaster_.readers_;
}

MessageBroadcaster::Reader::~Reader() {
  {
    std::lock_guard<std::mutex> lock(broadcaster_.mutex_);
    --broadcaster_.readers_;
  }
  broadcaster_.changed_.notify_all();
}

}  // namespace fwslam
