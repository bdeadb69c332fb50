#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "hal/queue/spsc_queue.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::hal {
namespace {

struct Big {
  int id = 0;
  char payload[1000] = {};
};

TEST(SpscQueue, HoldsExactlyItsCapacityAndRefusesWhenFull) {
  SpscQueue<int, 4> q;
  EXPECT_EQ(q.free_slots(), 4U);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(q.push(i));
  }
  EXPECT_EQ(q.free_slots(), 0U);
  EXPECT_FALSE(q.push(99));  // refused, queue unchanged
  EXPECT_EQ(q.pushed(), 4U);
  int out = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(out));
    EXPECT_EQ(out, i);  // first in, first out; 99 never got in
  }
  EXPECT_FALSE(q.pop(out));
  EXPECT_EQ(q.popped(), 4U);
  EXPECT_EQ(q.free_slots(), 4U);
}

// The tick's side of the store and the CAN log: pushing and popping never allocates, the slots are inside.
TEST(SpscQueue, PushAndPopDoNotAllocate) {
  auto q = std::make_unique<SpscQueue<Big, 64>>();
  Big value;
  Big out;
  const std::size_t before = test::thread_allocation_count();
  for (int round = 0; round < 1000; ++round) {
    value.id = round;
    ASSERT_TRUE(q->push(value));
    q->notify_consumer();
    ASSERT_TRUE(q->pop(out));
    ASSERT_EQ(out.id, round);
  }
  EXPECT_EQ(test::thread_allocation_count(), before);
}

// A consumer asleep in wait() is woken by notify_consumer(), and a notification that came between its
// last pop and its wait is not lost (wait returns at once).
TEST(SpscQueue, AWaitingConsumerIsWokenAndNoWakeUpIsLost) {
  SpscQueue<int, 8> q;
  const std::uint32_t stale = q.wake_token();
  ASSERT_TRUE(q.push(1));
  q.notify_consumer();
  auto late = std::async(std::launch::async, [&] { q.wait(stale); });
  EXPECT_EQ(late.wait_for(std::chrono::seconds(2)), std::future_status::ready) << "a wake-up was lost";

  auto consumer = std::async(std::launch::async, [&] {
    int sum = 0;
    int v = 0;
    while (sum < 1 + 2 + 3) {
      const std::uint32_t token = q.wake_token();
      bool got = false;
      while (q.pop(v)) {
        sum += v;
        got = true;
      }
      if (!got && sum < 6) {
        q.wait(token);
      }
    }
    return sum;
  });
  for (int v : {2, 3}) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the consumer is asleep by now
    ASSERT_TRUE(q.push(v));
    q.notify_consumer();
  }
  ASSERT_EQ(consumer.wait_for(std::chrono::seconds(2)), std::future_status::ready) << "the consumer slept on";
  EXPECT_EQ(consumer.get(), 6);
}

}  // namespace
}  // namespace robogame::hal
