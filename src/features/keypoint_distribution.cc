#include "fwslam/features/keypoint_distribution.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace fwslam {
namespace {

// Nodes narrower than this (pixels) are not split further: FAST corners sit on
// integer pixels and non-maximum suppression keeps them apart.
constexpr float kMinNodeSide = 1.f;

struct Node {
  float x0, y0, x1, y1;
  int begin, end;  // Range in the shared index array.
  int depth;       // Splits from the root.
  int Count() const { return end - begin; }
};

}  // namespace

std::vector<int> DistributeQuadtree(const std::vector<cv::KeyPoint>& keypoints,
                                    const cv::Rect2f& region, int target) {
  std::vector<int> order;
  order.reserve(keypoints.size());
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const cv::Point2f& p = keypoints[i].pt;
    if (p.x >= region.x && p.x < region.x + region.width && p.y >= region.y &&
        p.y < region.y + region.height) {
      order.push_back(static_cast<int>(i));
    }
  }
  if (target <= 0) return {};
  if (static_cast<int>(order.size()) <= target) return order;

  // Root nodes: vertical strips about as wide as the region is high, so the
  // quadrants stay near square on wide images.
  const int num_roots = std::max(1, static_cast<int>(std::lround(region.width / region.height)));
  const float root_width = region.width / static_cast<float>(num_roots);
  std::vector<Node> nodes;
  nodes.reserve(static_cast<size_t>(target) + 4 * num_roots);
  {
    auto first = order.begin();
    for (int r = 0; r < num_roots; ++r) {
      const float x1 = r + 1 == num_roots ? region.x + region.width : region.x + (r + 1) * root_width;
      auto last = std::partition(first, order.end(), [&](int i) { return keypoints[i].pt.x < x1; });
      if (last != first) {
        nodes.push_back({region.x + r * root_width, region.y, x1, region.y + region.height,
                         static_cast<int>(first - order.begin()), static_cast<int>(last - order.begin()), 0});
      }
      first = last;
    }
  }

  // Splits go breadth first (shallowest node first) so dense regions are cut
  // no finer than sparse ones; within a depth the most populated node goes
  // first, then the older one, so the result does not depend on heap internals.
  auto less = [&](int a, int b) {
    if (nodes[a].depth != nodes[b].depth) return nodes[a].depth > nodes[b].depth;
    if (nodes[a].Count() != nodes[b].Count()) return nodes[a].Count() < nodes[b].Count();
    return a > b;
  };
  std::priority_queue<int, std::vector<int>, decltype(less)> heap(less);
  std::vector<bool> alive(nodes.size(), true);
  auto splittable = [&](const Node& n) {
    return n.Count() > 1 && (n.x1 - n.x0) > kMinNodeSide && (n.y1 - n.y0) > kMinNodeSide;
  };
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (splittable(nodes[i])) heap.push(static_cast<int>(i));
  }
  int num_alive = static_cast<int>(nodes.size());
  while (num_alive < target && !heap.empty()) {
    const int parent_index = heap.top();
    heap.pop();
    const Node parent = nodes[static_cast<size_t>(parent_index)];
    alive[static_cast<size_t>(parent_index)] = false;
    --num_alive;
    const float xm = 0.5f * (parent.x0 + parent.x1), ym = 0.5f * (parent.y0 + parent.y1);
    auto begin = order.begin() + parent.begin, end = order.begin() + parent.end;
    auto split_y = std::partition(begin, end, [&](int i) { return keypoints[i].pt.y < ym; });
    auto split_top = std::partition(begin, split_y, [&](int i) { return keypoints[i].pt.x < xm; });
    auto split_bottom = std::partition(split_y, end, [&](int i) { return keypoints[i].pt.x < xm; });
    const int top = static_cast<int>(split_top - order.begin());
    const int middle = static_cast<int>(split_y - order.begin());
    const int bottom = static_cast<int>(split_bottom - order.begin());
    const int depth = parent.depth + 1;
    const Node children[4] = {{parent.x0, parent.y0, xm, ym, parent.begin, top, depth},
                              {xm, parent.y0, parent.x1, ym, top, middle, depth},
                              {parent.x0, ym, xm, parent.y1, middle, bottom, depth},
                              {xm, ym, parent.x1, parent.y1, bottom, parent.end, depth}};
    for (const Node& child : children) {
      if (child.Count() == 0) continue;
      nodes.push_back(child);
      alive.push_back(true);
      ++num_alive;
      if (splittable(child)) heap.push(static_cast<int>(nodes.size() - 1));
    }
  }

  std::vector<int> winners;
  winners.reserve(static_cast<size_t>(num_alive));
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!alive[n]) continue;
    int best = order[static_cast<size_t>(nodes[n].begin)];
    for (int k = nodes[n].begin + 1; k < nodes[n].end; ++k) {
      const int i = order[static_cast<size_t>(k)];
      if (keypoints[i].response > keypoints[best].response ||
          (keypoints[i].response == keypoints[best].response && i < best)) {
        best = i;
      }
    }
    winners.push_back(best);
  }
  if (static_cast<int>(winners.size()) > target) {
    std::sort(winners.begin(), winners.end(), [&](int a, int b) {
      if (keypoints[a].response != keypoints[b].response) return keypoints[a].response > keypoints[b].response;
      return a < b;
    });
    winners.resize(static_cast<size_t>(target));
  }
  std::sort(winners.begin(), winners.end());
  return winners;
}

}  // namespace fwslam
