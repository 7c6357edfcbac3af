#include "fwslam/viewer/viewer_server.h"

#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <thread>

#include <httplib.h>

#include "fwslam/core/error.h"
#include "fwslam/core/thread_name.h"
#include "fwslam/core/thread_priority.h"
#include "fwslam/viewer/web_assets.h"

namespace fwslam {
namespace {

/// Connections served at once: the open pages' streams and their asset requests.
constexpr size_t kConnectionThreads = 8;
/// A stream with nothing new sends a comment this often, so a closed page is
/// noticed (the write fails) and its connection thread freed.
constexpr std::chrono::milliseconds kKeepAlive{1000};
/// A page that stops reading for this long is dropped (it reconnects by itself).
constexpr time_t kWriteTimeout_s = 3;
/// The server threads' nice value above the caller's (the page can wait).
constexpr int kServerNice = 10;

/// httplib routes by regular expression: a literal path.
std::string LiteralPattern(std::string_view path) {
  std::string pattern;
  for (const char c : path) {
    if (c == '.') pattern += '\\';
    pattern += c;
  }
  return pattern;
}

std::string BindFailure(int error) {
  switch (error) {
    case EADDRINUSE:
      return "the port is in use";
    case EADDRNOTAVAIL:
      return "not an address of this machine";
    case EACCES:
      return "permission denied";
    default:
      return "the port is in use or the host is not an address of this machine";
  }
}

}  // namespace

struct ViewerServer::Impl {
  httplib::Server server;
  std::thread listener;
  std::atomic<bool> listener_done{false};  ///< listen_after_bind returned.
  bool stopped = false;
  MessageBroadcaster* broadcaster = nullptr;
};

ViewerServer::ViewerServer(const ViewerAddress& address, MessageBroadcaster& broadcaster)
    : impl_(std::make_unique<Impl>()), address_(address) {
  httplib::Server& server = impl_->server;
  impl_->broadcaster = &broadcaster;
  // httplib takes ownership of the pool it is handed.
  server.new_task_queue = [] { return new httplib::ThreadPool(kConnectionThreads); };
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a
  // second server would share the port instead of being refused.
  server.set_socket_options([](socket_t socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server.set_write_timeout(kWriteTimeout_s, 0);
  for (const WebAsset& asset : WebAssets()) {
    server.Get(LiteralPattern(asset.path), [asset](const httplib::Request&, httplib::Response& response) {
      response.set_content(asset.bytes.data(), asset.bytes.size(), std::string(asset.content_type).c_str());
      response.set_header("Cache-Control", "no-cache");
    });
  }
  server.Get("/events", [&broadcaster](const httplib::Request&, httplib::Response& response) {
    auto reader = std::make_shared<MessageBroadcaster::Reader>(broadcaster);
    response.set_header("Cache-Control", "no-cache");
    response.set_chunked_content_provider(
        "text/event-stream", [&broadcaster, reader](size_t, httplib::DataSink& sink) {
          const std::vector<MessageBroadcaster::Message> messages =
              broadcaster.WaitNewer(reader->cursor, kKeepAlive);
          if (broadcaster.Stopped()) {
            sink.done();
            return true;
          }
          if (messages.empty()) {
            static constexpr char kComment[] = ": keep-alive\n\n";
            return sink.write(kComment, sizeof(kComment) - 1);
          }
          for (const MessageBroadcaster::Message& message : messages) {
            if (!sink.write(message->data(), message->size())) return false;
          }
          return true;
        });
  });

  errno = 0;
  if (address.port == 0) {
    port_ = server.bind_to_any_port(address.host);
  } else {
    port_ = server.bind_to_port(address.host, address.port) ? address.port : -1;
  }
  if (port_ <= 0) {
    throw Error("cannot listen on " + address.ToString() + " (" + BindFailure(errno) + ")");
  }
  impl_->listener = std::thread([this] {
    NameCurrentThread("fw_viewer_http");
    // Below tracking, as the producer; the connection threads it starts inherit it.
    LowerCurrentThreadPriority(kServerNice);
    impl_->server.listen_after_bind();
    impl_->listener_done = true;
  });
}

ViewerServer::~ViewerServer() { Stop(); }

std::string ViewerServer::Url() const {
  ViewerAddress bound = address_;
  bound.port = port_;
  return "http://" + bound.ToString() + "/";
}

void ViewerServer::Stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->broadcaster->Stop();
  // Each open stream ends with its last chunk before the server stops, which
  // would cut it (a page would report an incomplete response); a page that
  // does not read is given up on after the write timeout.
  impl_->broadcaster->WaitForNoReaders(std::chrono::seconds(kWriteTimeout_s));
  // httplib's stop() does nothing before the listener thread has entered
  // its accept loop (microseconds after the constructor): wait for that.
  while (impl_->listener.joinable() && !impl_->server.is_running() && !impl_->listener_done) {
    std::this_thread::yield();
  }
  impl_->server.stop();
  if (impl_->listener.joinable()) impl_->listener.join();
}

}  // namespace fwslam
