// IdSource: the counters can be moved past loaded ids, never back, and stay
// unique while other threads take ids.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>
#include <vector>

#include "fwslam/map/ids.h"

namespace fwslam {
namespace {

TEST(IdSource, EnsureAtLeastRaisesButNeverLowers) {
  IdSource ids;
  EXPECT_EQ(ids.NextKeyFrameId(), KeyFrameId(0));
  ids.EnsureAtLeast({10, 20, 3});
  EXPECT_EQ(ids.NextKeyFrameId(), KeyFrameId(10));
  EXPECT_EQ(ids.NextMapPointId(), MapPointId(20));
  EXPECT_EQ(ids.NextMapId(), MapId(3));
  ids.EnsureAtLeast({5, 0, 100});  // Lower keyframe/point values change nothing.
  const NextIds next = ids.Peek();
  EXPECT_EQ(next.keyframe, 11u);
  EXPECT_EQ(next.map_point, 21u);
  EXPECT_EQ(next.map, 100u);
}

TEST(IdSource, IdsStayUniqueWhileRaisedConcurrently) {
  IdSource ids;
  constexpr int kPerThread = 20000;
  std::vector<std::vector<uint64_t>> taken(2);
  std::vector<std::thread> threads;
  for (auto& out : taken) {
    threads.emplace_back([&ids, &out] {
      for (int i = 0; i < kPerThread; ++i) out.push_back(ids.NextKeyFrameId().value());
    });
  }
  threads.emplace_back([&ids] {
    for (uint64_t value = 0; value < 30000; value += 7) ids.EnsureAtLeast({value, 0, 0});
  });
  for (std::thread& thread : threads) thread.join();
  std::set<uint64_t> all;
  for (const auto& out : taken) {
    EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));  // Each thread sees increasing ids.
    all.insert(out.begin(), out.end());
  }
  EXPECT_EQ(all.size(), 2u * kPerThread);
  EXPECT_GT(ids.Peek().keyframe, *all.rbegin());
}

}  // namespace
}  // namespace fwslam
