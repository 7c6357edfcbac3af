#include "fwslam/viewer/viewer_address.h"

#include <cctype>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

constexpr long kMaxPort = 65535;

[[noreturn]] void Bad(const std::string& text, const std::string& problem) {
  throw Error("'" + text + "': " + problem + " (expected PORT, HOST:PORT or [IPV6]:PORT)");
}

int ParsePort(const std::string& text, const std::string& port) {
  if (port.empty()) Bad(text, "no port");
  if (port.size() > 5) Bad(text, "the port must be 0-65535");
  for (const char c : port) {
    if (!std::isdigit(static_cast<unsigned char>(c))) Bad(text, "the port '" + port + "' is not a number");
  }
  const long value = std::stol(port);
  if (value > kMaxPort) Bad(text, "the port must be 0-65535");
  return static_cast<int>(value);
}

}  // namespace

std::string ViewerAddress::ToString() const {
  const bool ipv6 = host.find(':') != std::string::npos;
  return (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

bool ViewerAddress::IsLoopback() const {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

ViewerAddress ParseViewerAddress(const std::string& text) {
  ViewerAddress address;
  if (text.empty()) Bad(text, "empty");
  std::string port = text;
  if (text[0] == '[') {
    const size_t close = text.find(']');
    if (close == std::string::npos) Bad(text, "no ']' after the IPv6 address");
    address.host = text.substr(1, close - 1);
    if (address.host.empty()) Bad(text, "empty host");
    for (const char c : address.host) {
      if (!std::isxdigit(static_cast<unsigned char>(c)) && c != ':' && c != '.') Bad(text, "not an IPv6 address");
    }
    if (close + 1 >= text.size() || text[close + 1] != ':') Bad(text, "no ':PORT' after the IPv6 address");
    port = text.substr(close + 2);
  } else if (const size_t colon = text.rfind(':'); colon != std::string::npos) {
    address.host = text.substr(0, colon);
    if (address.host.empty()) Bad(text, "empty host");
    for (const char c : address.host) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') {
        Bad(text, "the host '" + address.host + "' has a character other than letters, digits, '.' and '-'");
      }
    }
    port = text.substr(colon + 1);
  }
  address.port = ParsePort(text, port);
  return address;
}

}  // namespace fwslam
