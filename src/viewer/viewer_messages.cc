#include "fwslam/viewer/viewer_messages.h"

#include <charconv>
#include <cmath>

#include "fwslam/core/error.h"
#include "fwslam/io/json_writer.h"

namespace fwslam {
namespace {

/// The shortest text that reads back to the same float; null if not finite
/// (JSON has no NaN). Floats: the page draws in float32 anyway.
void AppendNumber(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char text[32];
  const std::to_chars_result result = std::to_chars(text, text + sizeof(text), static_cast<float>(value));
  out.append(text, result.ptr);
}

/// Exactly, for seconds and counts.
void AppendExact(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char text[32];
  const std::to_chars_result result = std::to_chars(text, text + sizeof(text), value);
  out.append(text, result.ptr);
}

void AppendInteger(std::string& out, long long value) { out += std::to_string(value); }

class Fields {
 public:
  explicit Fields(std::string& out) : out_(out) { out_ += '{'; }
  std::string& Key(const char* key) {
    if (!first_) out_ += ',';
    first_ = false;
    out_ += '"';
    out_ += key;
    out_ += "\":";
    return out_;
  }
  void Close() { out_ += '}'; }

 private:
  std::string& out_;
  bool first_ = true;
};

void AppendPose(std::string& out, const SE3& T_w_c) {
  const Vec3 p = T_w_c.translation();
  const Quat q(T_w_c.rotation());
  out += "{\"p\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    AppendNumber(out, p[i]);
  }
  out += "],\"q\":[";
  const double qs[4] = {q.x(), q.y(), q.z(), q.w()};
  for (int i = 0; i < 4; ++i) {
    if (i) out += ',';
    AppendNumber(out, qs[i]);
  }
  out += "]}";
}

/// [a, b, ...] of integers.
void AppendIds(std::string& out, const std::vector<uint64_t>& values) {
  out += '[';
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += std::to_string(values[i]);
  }
  out += ']';
}

void AppendMap(std::string& out, const ViewerMap& map) {
  const MapGraphSnapshot& graph = map.graph;
  Fields fields(out);
  AppendInteger(fields.Key("id"), static_cast<long long>(graph.id.value()));
  fields.Key("active") += map.active ? "true" : "false";
  std::string& points = fields.Key("points");
  points += '[';
  for (size_t i = 0; i < graph.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (i || k) points += ',';
      AppendNumber(points, graph.points[i][k]);
    }
  }
  points += ']';
  std::string& keyframes = fields.Key("keyframes");
  keyframes += '[';
  for (size_t i = 0; i < graph.keyframes.size(); ++i) {
    const KeyFrameNode& node = graph.keyframes[i];
    if (i) keyframes += ',';
    keyframes += "{\"id\":" + std::to_string(node.id.value()) + ",\"t\":";
    AppendExact(keyframes, node.timestamp);
    keyframes += ',';
    std::string pose;
    AppendPose(pose, node.T_w_c);
    keyframes.append(pose, 1, pose.size() - 1);  // The pose's fields inside this object.
  }
  keyframes += ']';
  std::vector<uint64_t> spanning, covisibility, loops;
  if (map.active) {
    for (const KeyFrameNode& node : graph.keyframes) {
      if (node.parent) {
        spanning.push_back(node.id.value());
        spanning.push_back(node.parent->value());
      }
      for (const auto& [other, weight] : node.covisibles) {
        if (other <= node.id) continue;  // Each edge once.
        covisibility.push_back(node.id.value());
        covisibility.push_back(other.value());
        covisibility.push_back(static_cast<uint64_t>(weight));
      }
      for (const KeyFrameId other : node.loops) {
        if (other <= node.id) continue;
        loops.push_back(node.id.value());
        loops.push_back(other.value());
      }
    }
  }
  AppendIds(fields.Key("spanning"), spanning);
  AppendIds(fields.Key("covisibility"), covisibility);
  AppendIds(fields.Key("loops"), loops);
  fields.Close();
}

}  // namespace

std::string EncodeFrameMessage(const ViewerFrameState& f) {
  std::string out;
  out.reserve(256 + f.jpeg.size() * 4 / 3 + f.keypoints.size() * 16);
  Fields fields(out);
  AppendInteger(fields.Key("frame"), f.frame);
  AppendExact(fields.Key("t"), f.timestamp);
  fields.Key("state") += JsonWriter::Quote(f.state);
  fields.Key("tracked") += f.T_w_c ? "true" : "false";
  std::string& camera = fields.Key("camera");
  if (f.T_w_c) {
    AppendPose(camera, *f.T_w_c);
  } else {
    camera += "null";
  }
  AppendInteger(fields.Key("features"), f.features);
  AppendInteger(fields.Key("matches"), f.matches);
  AppendNumber(fields.Key("flapping_hz"), f.flapping_hz);
  AppendNumber(fields.Key("fps"), f.fps);
  AppendInteger(fields.Key("map"), static_cast<long long>(f.map));
  AppendInteger(fields.Key("keyframes"), static_cast<long long>(f.keyframes));
  AppendInteger(fields.Key("map_points"), static_cast<long long>(f.map_points));
  AppendInteger(fields.Key("loops"), static_cast<long long>(f.loops));
  AppendInteger(fields.Key("merges"), static_cast<long long>(f.merges));
  AppendInteger(fields.Key("maps"), static_cast<long long>(f.maps));
  AppendInteger(fields.Key("initializations"), f.initializations);
  AppendInteger(fields.Key("relocalizations"), f.relocalizations);
  fields.Key("run") += JsonWriter::Quote(f.run);
  std::string& image = fields.Key("image");
  if (f.jpeg.empty()) {
    image += "null";
  } else {
    image += "{\"w\":" + std::to_string(f.image_size.width) + ",\"h\":" + std::to_string(f.image_size.height) +
             ",\"jpeg\":\"" + Base64Encode(f.jpeg) + "\"}";
  }
  std::string& keypoints = fields.Key("keypoints");
  keypoints += '[';
  for (size_t i = 0; i < f.keypoints.size(); ++i) {
    if (i) keypoints += ',';
    AppendNumber(keypoints, std::round(f.keypoints[i].x * 10.0f) / 10.0f);
    keypoints += ',';
    AppendNumber(keypoints, std::round(f.keypoints[i].y * 10.0f) / 10.0f);
  }
  keypoints += ']';
  fields.Close();
  return out;
}

std::string EncodeMapMessage(const std::vector<ViewerMap>& maps) {
  std::string out;
  size_t points = 0;
  for (const ViewerMap& map : maps) points += map.graph.points.size();
  out.reserve(256 + points * 30);
  Fields fields(out);
  std::string& active = fields.Key("active");
  bool any_active = false;
  for (const ViewerMap& map : maps) {
    if (!map.active) continue;
    AppendInteger(active, static_cast<long long>(map.graph.id.value()));
    any_active = true;
    break;
  }
  if (!any_active) active += "null";
  std::string& list = fields.Key("maps");
  list += '[';
  for (size_t i = 0; i < maps.size(); ++i) {
    if (i) list += ',';
    AppendMap(list, maps[i]);
  }
  list += ']';
  fields.Close();
  return out;
}

std::string ServerSentEvent(const std::string& name, const std::string& data) {
  if (data.find('\n') != std::string::npos || name.find('\n') != std::string::npos) {
    throw Error("ServerSentEvent: a line break in the event");
  }
  return "event: " + name + "\ndata: " + data + "\n\n";
}

std::string Base64Encode(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (static_cast<uint8_t>(bytes[i]) << 16) | (static_cast<uint8_t>(bytes[i + 1]) << 8) |
                       static_cast<uint8_t>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const uint32_t v = (static_cast<uint8_t>(bytes[i]) << 16) | (two ? static_cast<uint8_t>(bytes[i + 1]) << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace fwslam
