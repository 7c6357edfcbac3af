#pragma once
// The viewer's stream: what the page (src/viewer/web/viewer.js) receives, as
// server-sent events of one-line JSON. Two kinds:
//
// "frame" (up to ViewerOptions::frame_rate_hz): the frame panel and the
//   current camera:
//   {"frame": push number, "t": timestamp s, "state": TrackingState text,
//    "tracked": bool, "camera": {"p": [x,y,z], "q": [qx,qy,qz,qw]} | null
//    (the real camera's T_w_c), "features", "matches", "flapping_hz", "fps",
//    "map": active map id, "keyframes", "map_points", "loops", "merges", "maps",
//    "initializations", "relocalizations", "run": "running" | "finished" |
//    the reason it stopped, "image": {"w", "h", "jpeg": base64} | null,
//    "keypoints": [x0,y0,x1,y1,...] (the matched keypoints, in the image's pixels)}
// "map" (up to ViewerOptions::map_rate_hz): every map of the Atlas:
//   {"active": id, "maps": [{"id", "active": bool, "points": [x,y,z,...],
//    "keyframes": [{"id", "t", "p": [x,y,z], "q": [qx,qy,qz,qw]}, ...],
//    "spanning": [child,parent,...], "covisibility": [a,b,weight,...],
//    "loops": [a,b,...]}]}
//   Edges name keyframes by id, each once (a < b for covisibility and loops);
//   maps other than the active one carry points and keyframes only.
// World coordinates are the map's (camera x right, y down, z forward at the
// first keyframe); numbers are floats, written as the shortest text that
// reads back to the same float.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "fwslam/core/types.h"
#include "fwslam/slam/system_summary.h"

namespace fwslam {

/// One "frame" message.
struct ViewerFrameState {
  int frame = 0;            ///< Push number (TrackedFrame::index).
  double timestamp = 0.0;   ///< Seconds.
  std::string state;        ///< ToString(TrackingState).
  std::optional<SE3> T_w_c; ///< The real camera's pose, when tracked.
  int features = 0;
  int matches = 0;
  double flapping_hz = 0.0;
  double fps = 0.0;         ///< Frames tracked per second of wall time, lately.
  uint64_t map = 0;         ///< Active map id.
  size_t keyframes = 0;     ///< Of the active map.
  size_t map_points = 0;
  size_t loops = 0;         ///< Loops closed so far.
  size_t merges = 0;        ///< Maps merged so far.
  size_t maps = 0;          ///< Maps in the Atlas.
  int initializations = 0;
  int relocalizations = 0;
  std::string run = "running";  ///< "running", "finished" or why the run stopped.
  cv::Size image_size;      ///< Of the JPEG.
  std::string jpeg;         ///< JPEG bytes; empty: no image.
  std::vector<cv::Point2f> keypoints;  ///< Matched keypoints, JPEG pixels.
};

/// One map of a "map" message.
struct ViewerMap {
  MapGraphSnapshot graph;
  bool active = false;
};

std::string EncodeFrameMessage(const ViewerFrameState& frame);
/// Edges are written for the active map only.
std::string EncodeMapMessage(const std::vector<ViewerMap>& maps);
/// A server-sent event: "event: NAME\ndata: DATA\n\n" (DATA has no newline).
std::string ServerSentEvent(const std::string& name, const std::string& data);
/// RFC 4648 base64 with padding.
std::string Base64Encode(const std::string& bytes);

}  // namespace fwslam
