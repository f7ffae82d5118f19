// Bounded lock-free single-producer/single-consumer queue of trivially copyable items.
// push() and pop() never block and never allocate: the storage is a fixed array inside the
// object. A push on a full queue fails and is counted (the item is dropped, the queue keeps its
// older items). One thread may push and one other thread may pop at the same time.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace fsw::io::dds {

template <typename T, std::size_t N>
class SpscQueue {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "items are copied with plain assignment");

 public:
  static constexpr std::size_t kCapacity = N;

  // Producer side. Returns false (and counts an overflow) when the queue is full.
  bool push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= N) {
      overflows_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[static_cast<std::size_t>(head & (N - 1))] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. Returns false when the queue is empty.
  bool pop(T* out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (tail == head) {
      return false;
    }
    *out = slots_[static_cast<std::size_t>(tail & (N - 1))];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer side: pops items and hands each to sink(const T&) until the queue is empty or max
  // items were taken (default: the capacity). Bounded whatever the producer does meanwhile.
  // Returns how many were taken.
  template <typename Sink>
  std::size_t drain(Sink&& sink, std::size_t max = N) noexcept {
    std::size_t n = 0;
    T item{};
    while (n < max && pop(&item)) {
      sink(item);
      ++n;
    }
    return n;
  }

  std::size_t size() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }
  std::uint64_t overflows() const noexcept { return overflows_.load(std::memory_order_relaxed); }
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_relaxed); }

 private:
  alignas(64) std::atomic<std::uint64_t> head_{0};   // written by the producer only
  alignas(64) std::atomic<std::uint64_t> tail_{0};   // written by the consumer only
  alignas(64) std::atomic<std::uint64_t> overflows_{0};
  std::array<T, N> slots_{};
};

}  // namespace fsw::io::dds
