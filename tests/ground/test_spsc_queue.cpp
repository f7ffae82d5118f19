// The bounded SPSC queue between the control thread and the DDS publisher thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "io/dds/spsc_queue.hpp"

using fsw::io::dds::SpscQueue;

TEST(SpscQueue, FifoOrderAndEmpty) {
  SpscQueue<int, 8> q;
  int v = 0;
  EXPECT_FALSE(q.pop(&v));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_EQ(q.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(q.pop(&v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.pop(&v));
  EXPECT_EQ(q.overflows(), 0u);
}

TEST(SpscQueue, OverflowIsCountedAndKeepsOlderItems) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_FALSE(q.push(99));
  EXPECT_FALSE(q.push(100));
  EXPECT_EQ(q.overflows(), 2u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(&v));
    EXPECT_EQ(v, i);
  }
  EXPECT_TRUE(q.push(5));  // space again after popping
  ASSERT_TRUE(q.pop(&v));
  EXPECT_EQ(v, 5);
}

TEST(SpscQueue, WrapsAroundManyTimes) {
  SpscQueue<std::uint64_t, 4> q;
  std::uint64_t v = 0;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    ASSERT_TRUE(q.push(i));
    ASSERT_TRUE(q.pop(&v));
    ASSERT_EQ(v, i);
  }
}

// One producer, one consumer running at the same time: every item that was pushed
// successfully arrives exactly once and in order; failed pushes are all counted.
TEST(SpscQueue, ConcurrentProducerConsumer) {
  static SpscQueue<std::uint64_t, 64> q;
  constexpr std::uint64_t kItems = 200000;
  std::uint64_t accepted = 0;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems; ++i) {
      if (q.push(i)) ++accepted;
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  bool first = true;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    std::uint64_t v = 0;
    bool any = false;
    while (q.pop(&v)) {
      any = true;
      if (!first && v <= last) ordered = false;
      first = false;
      last = v;
      ++received;
    }
    if (finished && !any) break;
  }
  producer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + q.overflows(), kItems);
}

// drain() takes at most the capacity per call, however fast the producer refills the queue: here
// the sink pushes a new item for every one it is handed (a producer keeping pace with the
// consumer), so a loop "pop until empty" would never return. Items come out in order.
TEST(SpscQueue, DrainIsBoundedByTheCapacityWhateverTheProducerDoes) {
  static SpscQueue<std::uint64_t, 64> q;
  std::uint64_t next = 0;
  while (q.push(next)) ++next;  // full: 0..63
  std::uint64_t expected = 0;
  bool ordered = true;
  const std::size_t taken = q.drain([&](const std::uint64_t& v) {
    ordered = ordered && v == expected++;
    EXPECT_TRUE(q.push(next++));  // refilled at once
  });
  EXPECT_EQ(taken, 64u);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(q.size(), 64u);  // the refills wait for the next pass
  EXPECT_EQ(q.overflows(), 1u);  // the push that found it full at the start
  // A smaller bound, and an empty queue.
  EXPECT_EQ(q.drain([](const std::uint64_t&) {}, 10), 10u);
  EXPECT_EQ(q.drain([](const std::uint64_t&) {}), 54u);
  EXPECT_EQ(q.drain([](const std::uint64_t&) {}), 0u);
}
