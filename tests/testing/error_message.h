#pragma once
// The one way the tests read an expected failure: the message of the
// fwslam::Error a call throws, compared exactly by the caller. Header-only;
// tests include it as "../testing/error_message.h".

#include <string>

#include "fwslam/core/error.h"

namespace fwslam::test {

/// what() of the fwslam::Error that f() throws, or "no error" when it returns.
template <typename F>
std::string ErrorMessage(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace fwslam::test
