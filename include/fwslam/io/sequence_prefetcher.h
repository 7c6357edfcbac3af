#pragma once
// Reads the frames of an ImageSequence ahead of their use, in a thread of its
// own: decoding a frame (with cv::imread on one core, measured 2026-12-21: a
// 1280x720 PNG ~17 ms, 1920x1080 ~41 ms) then overlaps the processing of the
// previous one instead of adding to it.
//
// Frames come out in order, each with its index and Read's outcome (a frame
// that cannot be decoded is delivered with its error, as Read returns it). An
// exception thrown by Read is rethrown by Next() in the caller's thread, after
// the frames read before it. The sequence must outlive the prefetcher, and
// nobody else may read it meanwhile (ImageSequence has one reader).

#include <cstddef>
#include <exception>
#include <optional>
#include <thread>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/io/image_sequence.h"

namespace fwslam {

class SequencePrefetcher {
 public:
  struct Item {
    std::size_t index = 0;
    ImageSequence::Frame frame;
  };

  /// Starts reading frames 0 .. count-1 (count <= sequence.size()), keeping at
  /// most `depth` (>= 1) decoded frames waiting.
  SequencePrefetcher(ImageSequence& sequence, std::size_t count, std::size_t depth);
  /// Stops reading (a frame being decoded is finished) and joins the thread.
  ~SequencePrefetcher();
  SequencePrefetcher(const SequencePrefetcher&) = delete;
  SequencePrefetcher& operator=(const SequencePrefetcher&) = delete;

  /// The next frame in order; std::nullopt after the last one. Rethrows what
  /// Read threw, once the frames before it have been taken.
  std::optional<Item> Next();

 private:
  // An item, or the exception that ended the reading.
  struct Slot {
    Item item;
    std::exception_ptr error;
  };
  void ReadAll(ImageSequence& sequence, std::size_t count);

  BlockingQueue<Slot> queue_;  // Thread-safe on its own; the only state shared with reader_.
  std::thread reader_;
};

}  // namespace fwslam
