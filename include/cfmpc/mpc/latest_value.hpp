#pragma once
// The latest value of something one thread produces and another consumes, each at its own rate
// (paper §IV: "each program is run with the latest available data"): a triple buffer.
//
//   LatestValue<Solution> exchange(prototype);      // three copies of the prototype, made here
//   writer:  exchange.back() = ...; exchange.publish();
//   reader:  const Solution& s = exchange.read();   // the newest published value
//
// Three slots: one the writer fills, one the reader holds, and one in the middle, named by an atomic
// index. publish() swaps the writer's slot with the middle one and read() swaps the reader's slot
// with the middle one if it holds something newer. Each side only ever touches the slot it owns, so
// a value is never torn and neither side waits: both are a single atomic exchange (wait-free), and a
// writer faster than the reader simply overwrites values the reader never saw.
//
// Exactly one writer thread and one reader thread. After construction nothing allocates, as long as
// assigning a T of the prototype's sizes does not (fixed-size Eigen, or dynamic Eigen of equal size).

#include <array>
#include <atomic>
#include <cstdint>

namespace cfmpc {

template <class T>
class LatestValue {
 public:
  explicit LatestValue(const T& prototype) : slots_{{Slot{prototype}, Slot{prototype}, Slot{prototype}}} {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  // Writer: the slot to fill before publish(). It holds stale data (whatever was in it last).
  T& back() { return slots_[back_].value; }

  // Writer: makes back() the latest value.
  void publish() {
    // release: the reader that takes this slot must see everything written into it.
    // acquire: the slot handed back may have just been released by the reader, whose reads of it
    // must be finished before the writer overwrites it.
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }

  // Reader: the newest published value, or the prototype if nothing was published yet. The
  // reference stays valid and unchanged until the next read().
  const T& read() {
    // relaxed: only a hint whether to swap; the exchange below is what orders the data.
    if (middle_.load(std::memory_order_relaxed) & kFresh)
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;  // same reasons as publish()
    return slots_[front_].value;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;  // the middle slot's index, 0..2
  static constexpr std::uint8_t kFresh = 0x4;  // set by publish(), cleared by read(): middle is unread

  // Each slot on its own cache lines, so that writing one does not invalidate the other side's.
  struct alignas(64) Slot {
    T value;
  };
  std::array<Slot, 3> slots_;
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;  // writer's own
  alignas(64) std::uint8_t front_ = 2;  // reader's own
};

}  // namespace cfmpc
