// The viewer's stream messages (viewer_messages.h) for a small hand-made map
// and a frame: every field the page (src/viewer/web/viewer.js) reads is there
// with the right value, parsed by Python's JSON parser (json_query.py), and
// the server-sent-event framing, base64 and the address parser.

#include <gtest/gtest.h>

#include "../app/app_test_helpers.h"
#include "fwslam/core/error.h"
#include "fwslam/viewer/viewer_address.h"
#include "fwslam/viewer/viewer_messages.h"

namespace fwslam::test {
namespace {

SE3 Pose(double x, double y, double z) {
  SE3 T = SE3::Identity();
  T.translation() = Vec3(x, y, z);
  return T;
}

/// Three keyframes in a row (a spanning chain 1 <- 2 <- 3), covisibility 1-2
/// (40 points) and 2-3 (35), a loop edge 1-3, four points; and a second,
/// inactive map of one keyframe and two points.
std::vector<ViewerMap> SmallAtlas() {
  ViewerMap active;
  active.active = true;
  active.graph.id = MapId(7);
  for (int i = 1; i <= 3; ++i) {
    KeyFrameNode node;
    node.id = KeyFrameId(i);
    node.timestamp = 0.5 * i;
    node.T_w_c = Pose(i, 0.0, 0.25 * i);
    if (i > 1) node.parent = KeyFrameId(i - 1);
    active.graph.keyframes.push_back(node);
  }
  active.graph.keyframes[0].covisibles = {{KeyFrameId(2), 40}};
  active.graph.keyframes[1].covisibles = {{KeyFrameId(1), 40}, {KeyFrameId(3), 35}};
  active.graph.keyframes[2].covisibles = {{KeyFrameId(2), 35}};
  active.graph.keyframes[0].loops = {KeyFrameId(3)};
  active.graph.keyframes[2].loops = {KeyFrameId(1)};
  active.graph.points = {Vec3(0.5, -1.0, 4.0), Vec3(1.5, -2.0, 5.0), Vec3(2.5, 0.125, 6.0), Vec3(3.0, 1.0, 7.0)};
  ViewerMap other;
  other.graph.id = MapId(3);
  KeyFrameNode lone;
  lone.id = KeyFrameId(90);
  lone.timestamp = 9.0;
  lone.T_w_c = Pose(-1, 0, 0);
  lone.covisibles = {{KeyFrameId(91), 50}};  // Not sent: edges are the active map's only.
  other.graph.keyframes.push_back(lone);
  other.graph.points = {Vec3(-1, -1, 3), Vec3(-2, -1, 3)};
  return {other, active};
}

class ViewerMessages : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshDir("viewer_messages"); }
  /// The values at `paths` of `json`, through Python's parser.
  std::vector<std::string> Query(const std::string& json, const std::vector<std::string>& paths) {
    const std::string file = dir_ + "/message.json";
    WriteText(file, json);
    return JsonQuery(file, paths, dir_);
  }
  std::string dir_;
};

TEST_F(ViewerMessages, MapMessageHasPointsKeyframesAndEdgesOfTheActiveMap) {
  const std::string json = EncodeMapMessage(SmallAtlas());
  EXPECT_EQ(json.find('\n'), std::string::npos) << "one line, for a server-sent event";
  const std::vector<std::string> v = Query(
      json, {"active", "maps.#", "maps.1.id", "maps.1.active", "maps.1.points", "maps.1.keyframes.#",
             "maps.1.keyframes.2.id", "maps.1.keyframes.2.t", "maps.1.keyframes.2.p", "maps.1.keyframes.2.q",
             "maps.1.spanning", "maps.1.covisibility", "maps.1.loops", "maps.0.id", "maps.0.active",
             "maps.0.points", "maps.0.keyframes.0.p", "maps.0.covisibility", "maps.0.spanning"});
  EXPECT_EQ(v[0], "7");
  EXPECT_EQ(v[1], "2");
  EXPECT_EQ(v[2], "7");
  EXPECT_EQ(v[3], "true");
  EXPECT_EQ(v[4], "[0.5,-1,4,1.5,-2,5,2.5,0.125,6,3,1,7]");  // Flat x,y,z (integral floats are written without a fraction).
  EXPECT_EQ(v[5], "3");
  EXPECT_EQ(v[6], "3");
  EXPECT_EQ(v[7], "1.5");
  EXPECT_EQ(v[8], "[3,0,0.75]");
  EXPECT_EQ(v[9], "[0,0,0,1]");  // x, y, z, w: identity.
  EXPECT_EQ(v[10], "[2,1,3,2]");          // child, parent pairs.
  EXPECT_EQ(v[11], "[1,2,40,2,3,35]");    // a, b, weight; each edge once.
  EXPECT_EQ(v[12], "[1,3]");              // Each loop edge once.
  EXPECT_EQ(v[13], "3");
  EXPECT_EQ(v[14], "false");
  EXPECT_EQ(v[15], "[-1,-1,3,-2,-1,3]");
  EXPECT_EQ(v[16], "[-1,0,0]");
  EXPECT_EQ(v[17], "[]") << "edges of maps other than the active one are not sent";
  EXPECT_EQ(v[18], "[]");
}

TEST_F(ViewerMessages, RotationIsTheCameraToWorldQuaternion) {
  std::vector<ViewerMap> maps(1);
  maps[0].active = true;
  KeyFrameNode node;
  // Camera turned 90 degrees about world y: its z (forward) axis is world x.
  node.T_w_c = SE3::Identity();
  node.T_w_c.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
  maps[0].graph.keyframes.push_back(node);
  const std::vector<std::string> v = Query(EncodeMapMessage(maps), {"maps.0.keyframes.0.q.1", "maps.0.keyframes.0.q.3"});
  EXPECT_NEAR(std::stod(v[0]), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(std::stod(v[1]), std::sqrt(0.5), 1e-6);
}

TEST_F(ViewerMessages, FrameMessageHasTheCountersTheImageAndTheMatchedKeypoints) {
  ViewerFrameState frame;
  frame.frame = 42;
  frame.timestamp = 1.4;
  frame.state = "OK";
  frame.T_w_c = Pose(1, 2, 3);
  frame.features = 1500;
  frame.matches = 321;
  frame.flapping_hz = 8.0;
  frame.fps = 29.5;
  frame.map = 7;
  frame.keyframes = 12;
  frame.map_points = 900;
  frame.loops = 1;
  frame.merges = 4;
  frame.maps = 2;
  frame.initializations = 1;
  frame.relocalizations = 3;
  frame.image_size = cv::Size(480, 270);
  frame.jpeg = std::string("\xff\xd8\xff\xe0", 4);
  frame.keypoints = {{10.04f, 20.5f}, {300.0f, 100.25f}};
  const std::string json = EncodeFrameMessage(frame);
  const std::vector<std::string> v =
      Query(json, {"frame", "t", "state", "tracked", "camera.p", "features", "matches", "flapping_hz", "fps", "map",
                   "keyframes", "map_points", "loops", "merges", "maps", "initializations", "relocalizations", "run",
                   "image.w", "image.h", "image.jpeg", "keypoints"});
  const std::vector<std::string> expected = {
      "42", "1.4", "\"OK\"", "true", "[1,2,3]", "1500", "321", "8", "29.5", "7", "12", "900", "1", "4", "2",
      "1", "3", "\"running\"", "480", "270", "\"/9j/4A==\"", "[10,20.5,300,100.3]"};
  ASSERT_EQ(v.size(), expected.size());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], expected[i]) << "field " << i;

  ViewerFrameState lost;
  lost.state = "LOST";
  lost.run = "stopped by SIGINT";
  const std::vector<std::string> w = Query(EncodeFrameMessage(lost), {"tracked", "camera", "image", "keypoints", "run"});
  EXPECT_EQ(w[0], "false");
  EXPECT_EQ(w[1], "null");
  EXPECT_EQ(w[2], "null");
  EXPECT_EQ(w[3], "[]");
  EXPECT_EQ(w[4], "\"stopped by SIGINT\"");
}

TEST(ViewerStream, ServerSentEventFraming) {
  EXPECT_EQ(ServerSentEvent("map", "{\"a\":1}"), "event: map\ndata: {\"a\":1}\n\n");
  EXPECT_THROW(ServerSentEvent("map", "two\nlines"), Error);
}

TEST(ViewerStream, Base64) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\0\xff", 2)), "AP8=");
}

TEST(ViewerAddressParsing, AcceptsPortHostPortAndIpv6) {
  ViewerAddress a = ParseViewerAddress("8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  EXPECT_TRUE(a.IsLoopback());
  a = ParseViewerAddress("0.0.0.0:0");
  EXPECT_EQ(a.host, "0.0.0.0");
  EXPECT_EQ(a.port, 0);
  EXPECT_FALSE(a.IsLoopback());
  a = ParseViewerAddress("localhost:65535");
  EXPECT_EQ(a.host, "localhost");
  EXPECT_EQ(a.port, 65535);
  a = ParseViewerAddress("[::1]:9000");
  EXPECT_EQ(a.host, "::1");
  EXPECT_EQ(a.port, 9000);
  EXPECT_EQ(a.ToString(), "[::1]:9000");
}

TEST(ViewerAddressParsing, RejectsBadTextWithOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty"},
      {"abc", "the port 'abc' is not a number"},
      {"host:", "no port"},
      {":80", "empty host"},
      {"host:65536", "the port must be 0-65535"},
      {"host:123456", "the port must be 0-65535"},
      {"ho st:80", "has a character other than"},
      {"[::1:80", "no ']'"},
      {"[::1]80", "no ':PORT'"},
      {"8080x", "is not a number"}};
  for (const auto& [text, problem] : cases) {
    try {
      ParseViewerAddress(text);
      ADD_FAILURE() << "'" << text << "' accepted";
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("'" + text + "': ", 0), 0u) << message;
      EXPECT_NE(message.find(problem), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace fwslam::test
