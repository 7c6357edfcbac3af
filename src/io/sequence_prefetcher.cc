#include "fwslam/io/sequence_prefetcher.h"

#include <string>

#include "fwslam/core/error.h"
#include "fwslam/core/thread_name.h"

namespace fwslam {

SequencePrefetcher::SequencePrefetcher(ImageSequence& sequence, std::size_t count, std::size_t depth)
    : queue_(depth) {
  if (depth == 0) throw Error("SequencePrefetcher: depth must be at least 1");
  if (count > sequence.size())
    throw Error("SequencePrefetcher: " + std::to_string(count) + " frames asked of " + sequence.path() +
                ", which has " + std::to_string(sequence.size()));
  reader_ = std::thread([this, &sequence, count] {
    NameCurrentThread("fw_reader");
    ReadAll(sequence, count);
  });
}

SequencePrefetcher::~SequencePrefetcher() {
  queue_.Stop();
  reader_.join();
}

void SequencePrefetcher::ReadAll(ImageSequence& sequence, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    Slot slot;
    slot.item.index = i;
    try {
      slot.item.frame = sequence.Read(i);
    } catch (...) {
      slot.error = std::current_exception();
    }
    const bool failed = slot.error != nullptr;
    if (!queue_.Push(std::move(slot)) || failed) break;
  }
  // Nothing more will come: Next() returns what is queued, then std::nullopt.
  queue_.Stop();
}

std::optional<SequencePrefetcher::Item> SequencePrefetcher::Next() {
  std::optional<Slot> slot = queue_.Pop();
  if (!slot) return std::nullopt;
  if (slot->error) std::rethrow_exception(slot->error);
  return std::move(slot->item);
}

}  // namespace fwslam
