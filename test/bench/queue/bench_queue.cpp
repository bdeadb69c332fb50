// The cost of the lock-free queue's push on the tick's side: the queue alone (push then pop on one thread,
// no contention) and CandumpLog::record (5 frames, one tick's traffic) with its writer draining into
// /dev/null.
//   cmake --preset release && cmake --build --preset release --target bench_queue
//   build/release/test/bench/queue/bench_queue

#include <benchmark/benchmark.h>
#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "hal/can/candump_log.hpp"
#include "hal/queue/spsc_queue.hpp"

namespace {

struct Frame24 {  // the size of a candump entry: stamp and can_frame
  std::int64_t stamp_ns;
  can_frame frame;
};

struct Message1k {  // the order of a store message (a chunk of case updates)
  std::uint8_t bytes[1024];
};

template <typename T>
void BM_QueuePushPop(benchmark::State& state) {
  static robogame::hal::SpscQueue<T, 256> queue;
  T value{};
  T out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(queue.push(value));
    benchmark::DoNotOptimize(queue.pop(out));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_QueuePushPop<Frame24>);
BENCHMARK(BM_QueuePushPop<Message1k>);

void BM_CandumpRecord(benchmark::State& state) {
  std::string error;
  auto log = robogame::hal::can::CandumpLog::open("/dev/null", "can0", error);
  if (!log) {
    state.SkipWithError(error.c_str());
    return;
  }
  can_frame frame{};
  frame.can_id = 0x201;
  frame.len = 8;
  std::int64_t t = 0;
  std::uint64_t ticks = 0;
  // A tick's traffic (5 frames) per iteration; the ring is drained, untimed, every 128 ticks (640 frames,
  // well below its 4096) so that what is timed is a push into a ring with room, not a refusal.
  for (auto _ : state) {
    // Manual time: only the five record() calls, not the drains nor the benchmark's own pausing.
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 5; ++i) {
      benchmark::DoNotOptimize(log->record(robogame::core::time_from_ns(t += 1000), frame));
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if ((++ticks & 127U) == 0) {
      log->flush();
    }
  }
  log->flush();
  state.counters["dropped"] = static_cast<double>(log->dropped());
  state.SetItemsProcessed(state.iterations() * 5);
}
BENCHMARK(BM_CandumpRecord)->Iterations(20000)->UseManualTime();  // bounded: each drain waits for the writer

}  // namespace

BENCHMARK_MAIN();
