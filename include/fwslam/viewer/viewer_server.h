#pragma once
// ViewerServer: the viewer's HTTP side (cpp-httplib). Serves the embedded page
// (web_assets.h) and, at /events, the MessageBroadcaster's channels as
// server-sent events, each open page reading at its own pace in a connection
// thread of its own. Read-only: GET requests only; the page watches, it
// cannot steer. Threads: fw_viewer_http (the listener) and the connection
// pool it starts (named the same).

#include <memory>
#include <string>

#include "fwslam/viewer/message_broadcaster.h"
#include "fwslam/viewer/viewer_address.h"

namespace fwslam {

class ViewerServer {
 public:
  /// Binds `address` and starts serving. Throws Error("cannot listen on
  /// HOST:PORT (<reason>)") when the port is in use or the host is not an
  /// address of this machine. `broadcaster` must outlive this.
  ViewerServer(const ViewerAddress& address, MessageBroadcaster& broadcaster);
  /// Stop().
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// The port bound (the one chosen when the address asked for port 0).
  int Port() const { return port_; }
  /// http://HOST:PORT/
  std::string Url() const;
  /// Stops the broadcaster (every open stream ends), closes the listener and
  /// joins its threads. Idempotent.
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ViewerAddress address_;
  int port_ = 0;
};

}  // namespace fwslam
