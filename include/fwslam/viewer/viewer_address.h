#pragma once
// Where the live viewer listens: mono_fw's --viewer [HOST:]PORT.

#include <string>

namespace fwslam {

struct ViewerAddress {
  /// Loopback unless a host is given: the page is for this machine (or an SSH
  /// tunnel) unless the user asks to serve the network.
  std::string host = "127.0.0.1";
  int port = 0;  ///< 0: any free port (the viewer says which).
  /// HOST:PORT, IPv6 hosts in brackets.
  std::string ToString() const;
  /// 127.0.0.0/8, ::1 or localhost.
  bool IsLoopback() const;
};

/// Parses "PORT", "HOST:PORT" or "[IPV6]:PORT" (HOST: letters, digits, '.',
/// '-'; PORT: 0-65535). Throws Error("'<text>': <what is wrong>").
ViewerAddress ParseViewerAddress(const std::string& text);

}  // namespace fwslam
