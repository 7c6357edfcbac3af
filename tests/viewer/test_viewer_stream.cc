// The viewer's stream under load: the MessageBroadcaster hands each reader the
// newest message and never waits for one; through the real server
// (ViewerServer on loopback), a page that stops reading does not slow the
// producer and does not keep another page from getting the newest message;
// the server serves the page and refuses a port in use.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <future>
#include <thread>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/viewer/message_broadcaster.h"
#include "fwslam/viewer/viewer_messages.h"
#include "fwslam/viewer/viewer_server.h"

namespace fwslam::test {
namespace {

using std::chrono::milliseconds;

/// A TCP connection to 127.0.0.1:port; `receive_buffer` > 0 sets SO_RCVBUF
/// (small: the kernel stops taking data for a reader that does not read).
class Connection {
 public:
  Connection(int port, int receive_buffer = 0) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    if (receive_buffer > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) throw Error("connect failed");
  }
  ~Connection() { close(fd_); }
  void Send(const std::string& text) {
    if (send(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) throw Error("send failed");
  }
  /// Reads until `marker` has arrived (true) or `timeout` passed (false);
  /// keeps only the last bytes read, so a long stream needs no memory.
  bool ReadUntil(const std::string& marker, milliseconds timeout) {
    const Timer timer;
    std::string tail;
    char buffer[65536];
    while (timer.ElapsedMs() < timeout.count()) {
      pollfd fd{fd_, POLLIN, 0};
      if (poll(&fd, 1, 50) <= 0) continue;
      const ssize_t got = recv(fd_, buffer, sizeof(buffer), 0);
      if (got <= 0) return false;
      tail.append(buffer, static_cast<size_t>(got));
      if (all_.size() < kStartBytes) all_.append(buffer, std::min(static_cast<size_t>(got), kStartBytes - all_.size()));
      if (tail.find(marker) != std::string::npos) return true;
      if (tail.size() > 2 * marker.size() + 65536) tail.erase(0, tail.size() - marker.size());
    }
    return false;
  }
  /// The first kStartBytes bytes read (the headers).
  const std::string& Start() const { return all_; }

 private:
  static constexpr size_t kStartBytes = 4096;
  int fd_;
  std::string all_;
};

std::string Request(const std::string& method, const std::string& path) {
  return method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";
}

/// A message of `bytes` bytes that names its sequence number.
std::string Numbered(int number, size_t bytes) {
  const std::string head = "{\"seq\":" + std::to_string(number) + ",\"pad\":\"";
  return ServerSentEvent("frame", head + std::string(bytes, 'x') + "\"}");
}

bool WaitForReaders(const MessageBroadcaster& broadcaster, size_t readers) {
  const Timer timer;
  while (broadcaster.Readers() < readers) {
    if (timer.ElapsedMs() > 5000) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

TEST(MessageBroadcaster, ReaderGetsTheNewestMessageOfEachChannel) {
  MessageBroadcaster broadcaster(2);
  MessageBroadcaster::Cursor cursor;
  EXPECT_TRUE(broadcaster.WaitNewer(cursor, milliseconds(1)).empty()) << "nothing published yet";
  for (int i = 1; i <= 100; ++i) broadcaster.Publish(0, "frame " + std::to_string(i));
  broadcaster.Publish(1, "map 1");
  const std::vector<MessageBroadcaster::Message> got = broadcaster.WaitNewer(cursor, milliseconds(1));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(*got[0], "frame 100") << "the 99 older frames are skipped";
  EXPECT_EQ(*got[1], "map 1");
  EXPECT_TRUE(broadcaster.WaitNewer(cursor, milliseconds(1)).empty()) << "nothing newer";
  broadcaster.Publish(0, "frame 101");
  const std::vector<MessageBroadcaster::Message> next = broadcaster.WaitNewer(cursor, milliseconds(1));
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(*next[0], "frame 101");
  MessageBroadcaster::Cursor late;  // A page opened now gets the latest of both.
  EXPECT_EQ(broadcaster.WaitNewer(late, milliseconds(1)).size(), 2u);
}

TEST(MessageBroadcaster, StopWakesAWaitingReader) {
  MessageBroadcaster broadcaster(1);
  MessageBroadcaster::Cursor cursor;
  std::future<size_t> waiting = std::async(std::launch::async, [&] {
    return broadcaster.WaitNewer(cursor, milliseconds(10000)).size();
  });
  std::this_thread::sleep_for(milliseconds(50));
  const Timer timer;
  broadcaster.Stop();
  ASSERT_EQ(waiting.wait_for(std::chrono::seconds(2)), std::future_status::ready);
  EXPECT_EQ(waiting.get(), 0u);
  EXPECT_LT(timer.ElapsedMs(), 1000.0);
  EXPECT_TRUE(broadcaster.Stopped());
}

TEST(ViewerServer, SlowPageDoesNotBlockTheProducerNorTheOtherPages) {
  MessageBroadcaster broadcaster(1);
  ViewerAddress address;  // 127.0.0.1, any free port.
  ViewerServer server(address, broadcaster);
  ASSERT_GT(server.Port(), 0);
  // The slow page reads its headers and then nothing: once its socket
  // buffers are full, the server's write to it blocks (in its own thread).
  Connection slow(server.Port(), 4096);
  slow.Send(Request("GET", "/events"));
  Connection fast(server.Port());
  fast.Send(Request("GET", "/events"));
  ASSERT_TRUE(WaitForReaders(broadcaster, 2));

  // 100 messages of 256 KB: 25 MB, far beyond what the slow page's buffers hold.
  constexpr int kMessages = 100;
  constexpr size_t kBytes = 256 * 1024;
  std::vector<std::string> messages;
  for (int i = 1; i <= kMessages; ++i) messages.push_back(Numbered(i, kBytes));
  double slowest_ms = 0.0;
  const Timer all;
  for (int i = 0; i < kMessages; ++i) {
    const Timer one;
    broadcaster.Publish(0, std::move(messages[i]));
    slowest_ms = std::max(slowest_ms, one.ElapsedMs());
    std::this_thread::sleep_for(milliseconds(2));  // A producer's pace, 500 Hz.
  }
  const double publishing_ms = all.ElapsedMs();
  std::printf("viewer stream: %d x %zu KB published in %.1f ms, slowest Publish %.3f ms\n", kMessages,
              kBytes / 1024, publishing_ms, slowest_ms);
  // Publish swaps a pointer under a mutex (microseconds; tens of ms when the
  // loaded test machine deschedules this thread). Had it waited for the slow
  // page, one call would have taken the server's write timeout (3 s), after
  // which the page is dropped.
  EXPECT_LT(slowest_ms, 1000.0);
  EXPECT_LT(publishing_ms, 3000.0);
  EXPECT_TRUE(fast.ReadUntil("{\"seq\":" + std::to_string(kMessages) + ",", milliseconds(10000)))
      << "the fast page gets the newest message";
  EXPECT_NE(fast.Start().find("Content-Type: text/event-stream"), std::string::npos) << fast.Start();

  const Timer stopping;
  server.Stop();  // Waits at most for the slow page's write timeout.
  EXPECT_LT(stopping.ElapsedMs(), 6000.0);
}

TEST(ViewerServer, ServesThePageAndTheLibraryReadOnly) {
  MessageBroadcaster broadcaster(1);
  ViewerServer server(ViewerAddress{}, broadcaster);
  EXPECT_EQ(server.Url(), "http://127.0.0.1:" + std::to_string(server.Port()) + "/");
  {
    Connection page(server.Port());
    page.Send(Request("GET", "/"));
    EXPECT_TRUE(page.ReadUntil("</html>", milliseconds(5000)));
    EXPECT_EQ(page.Start().rfind("HTTP/1.1 200", 0), 0u) << page.Start();
    EXPECT_NE(page.Start().find("<title>FW-ORB-SLAM viewer</title>"), std::string::npos);
  }
  {
    Connection library(server.Port());
    library.Send(Request("GET", "/vendor/three.module.js"));
    EXPECT_TRUE(library.ReadUntil("from './three.core.js'", milliseconds(5000)));
    EXPECT_EQ(library.Start().rfind("HTTP/1.1 200", 0), 0u);
    EXPECT_NE(library.Start().find("Content-Type: application/javascript"), std::string::npos) << library.Start();
  }
  for (const auto& [method, path] : std::vector<std::pair<std::string, std::string>>{
           {"GET", "/nothing-here"}, {"POST", "/events"}, {"PUT", "/"}, {"DELETE", "/"}}) {
    Connection other(server.Port());
    other.Send(Request(method, path));
    other.ReadUntil("\r\n\r\n", milliseconds(5000));
    EXPECT_EQ(other.Start().rfind("HTTP/1.1 200", 0), std::string::npos) << method << " " << path;
  }
}

TEST(ViewerServer, PortInUseIsOneLineNamingTheAddress) {
  MessageBroadcaster broadcaster(1);
  ViewerServer first(ViewerAddress{}, broadcaster);
  ViewerAddress same;
  same.port = first.Port();
  MessageBroadcaster other(1);
  try {
    ViewerServer second(same, other);
    FAIL() << "a second server took port " << same.port;
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot listen on 127.0.0.1:" + std::to_string(same.port) + " (the port is in use)");
  }
}

}  // namespace
}  // namespace fwslam::test
