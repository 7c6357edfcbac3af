#pragma once
// Even spatial distribution of keypoints by a quadtree.

#include <vector>

#include <opencv2/core.hpp>

namespace fwslam {

/// Returns the indices (ascending) of at most `target` keypoints spread evenly
/// over `region`: the region is cut into near-square root nodes, then the most
/// populated node is split into four quadrants, repeatedly, until there are
/// `target` nodes or every node holds one keypoint; each node keeps its
/// strongest response (ties: lowest index). If the last split overshoots, the
/// strongest `target` node winners are kept. Keypoints outside `region` are
/// ignored. Deterministic.
std::vector<int> DistributeQuadtree(const std::vector<cv::KeyPoint>& keypoints,
                                    const cv::Rect2f& region, int target);

}  // namespace fwslam
