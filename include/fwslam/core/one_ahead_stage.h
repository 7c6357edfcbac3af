#pragma once
// One stage of a frame pipeline: a function applied to a stream of items in
// order, either inline (in the caller's thread) or in a worker thread one item
// ahead. Threaded, Push(item k) hands k to the worker and returns item k-1's
// output, so the caller works on k-1 while the worker computes k; on two or
// more cores the function leaves the caller's critical path.
//
// Both modes give the same outputs in the same order (the threaded one a Push
// later, Flush returns the last). An exception the function throws is rethrown
// by the call that would have returned that item's output. One caller thread
// uses a stage; the function runs in one thread only (inline: the caller's).

#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/core/error.h"
#include "fwslam/core/thread_name.h"

namespace fwslam {

template <typename In, typename Out>
class OneAheadStage {
 public:
  using Function = std::function<Out(In)>;

  OneAheadStage(Function function, bool threaded, const std::string& thread_name)
      : function_(std::move(function)), threaded_(threaded) {
    if (threaded_) {
      worker_ = std::thread([this, thread_name] {
        NameCurrentThread(thread_name);
        Work();
      });
    }
  }
  /// Stops and joins the worker (an item still inside is dropped).
  ~OneAheadStage() {
    if (!threaded_) return;
    jobs_.Stop();
    results_.Stop();
    worker_.join();
  }
  OneAheadStage(const OneAheadStage&) = delete;
  OneAheadStage& operator=(const OneAheadStage&) = delete;

  /// Inline: the item's output. Threaded: the previous item's output (none
  /// for the first item after construction or a Flush).
  std::optional<Out> Push(In item) {
    if (!threaded_) return function_(std::move(item));
    const bool had_pending = pending_;
    if (!jobs_.Push(std::move(item))) throw Error("OneAheadStage: pushed after the stage stopped");
    pending_ = true;  // This item's, whether or not the previous one's rethrows.
    if (!had_pending) return std::nullopt;
    return TakeResult();
  }

  /// The output of the item still inside (threaded mode), if any.
  std::optional<Out> Flush() {
    if (!pending_) return std::nullopt;
    pending_ = false;
    return TakeResult();
  }

  bool Threaded() const { return threaded_; }

 private:
  struct Result {
    std::optional<Out> out;
    std::exception_ptr error;
  };

  Out TakeResult() {
    std::optional<Result> result = results_.Pop();
    if (!result) throw Error("OneAheadStage: the stage stopped");
    if (result->error) std::rethrow_exception(result->error);
    return std::move(*result->out);
  }

  void Work() {
    while (std::optional<In> item = jobs_.Pop()) {
      Result result;
      try {
        result.out = function_(std::move(*item));
      } catch (...) {
        result.error = std::current_exception();
      }
      if (!results_.Push(std::move(result))) return;
    }
  }

  Function function_;  ///< Called by worker_ only (threaded) or by the caller (inline).
  const bool threaded_;
  BlockingQueue<In> jobs_{1};          ///< Caller -> worker_; thread-safe itself.
  BlockingQueue<Result> results_{1};   ///< worker_ -> caller, one per item.
  bool pending_ = false;               ///< An item's output not yet taken; caller thread only.
  std::thread worker_;                 ///< Joined by the destructor.
};

}  // namespace fwslam
