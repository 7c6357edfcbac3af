#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "fwslam/core/blocking_queue.h"

namespace fwslam {
namespace {

TEST(BlockingQueue, DeliversInOrderAcrossThreads) {
  BlockingQueue<int> queue(4);
  std::vector<int> received;
  std::thread consumer([&] {
    while (auto item = queue.Pop()) received.push_back(*item);
  });
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(queue.Push(i));
  while (queue.Size() > 0) std::this_thread::yield();
  queue.Stop();
  consumer.join();
  ASSERT_EQ(received.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(received[static_cast<size_t>(i)], i);
}

TEST(BlockingQueue, StopReleasesBlockedProducerAndConsumer) {
  BlockingQueue<int> full(1);
  ASSERT_TRUE(full.Push(1));
  std::thread producer([&] { EXPECT_FALSE(full.Push(2)); });
  BlockingQueue<int> empty(1);
  std::thread consumer([&] { EXPECT_FALSE(empty.Pop().has_value()); });
  full.Stop();
  empty.Stop();
  producer.join();
  consumer.join();
  EXPECT_EQ(full.Pop(), 1);  // Queued items survive Stop().
  EXPECT_FALSE(full.Pop().has_value());
}

}  // namespace
}  // namespace fwslam
