#pragma once
// Text read from a file, made fit to quote in a one-line error message or
// warning (core/error.h): a parser quoting the line it rejects must not pass a
// line break, a NUL or a terminal escape sequence through to the user's
// screen, nor a megabyte-long line.

#include <cstddef>
#include <cstdio>
#include <string>

namespace fwslam {

/// Longest excerpt of a file's content a message quotes.
inline constexpr size_t kMaxQuotedChars = 80;

/// `text` with control bytes as \xNN, cut after kMaxQuotedChars with "...".
inline std::string Quoted(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < kMaxQuotedChars; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", byte);
      out += escaped;
    } else {
      out += text[i];
    }
  }
  if (text.size() > kMaxQuotedChars) out += "...";
  return out;
}

}  // namespace fwslam
