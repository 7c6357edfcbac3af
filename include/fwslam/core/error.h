#pragma once
// Errors. A library never exits: contract violations and bad inputs throw
// fwslam::Error with a one-line message that names the file or key at fault;
// executables catch it in main, print it and return non-zero.

#include <stdexcept>
#include <string>

namespace fwslam {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Error("<where>: <what>") — e.g. ThrowInputError("seq/times.txt", "line 3 is not a number").
[[noreturn]] inline void ThrowInputError(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

}  // namespace fwslam
