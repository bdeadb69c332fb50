// The face's share of a tick: choosing the expression and frame (Face::step), and writing a changed frame
// to the head (HeadDisplay::show: one 17-byte transaction, here to the emulated chip's socket).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <string>

#include "app/face/face_file.hpp"
#include "app/robogame-rig/emulators/head/emulated_head.hpp"
#include "firmware/face/face.hpp"
#include "hal/head/head_display.hpp"

namespace {

using namespace robogame;

void BM_FaceStep(benchmark::State& state) {
  face::FaceTable table;
  (void)face_file::parse_face_text(face_file::builtin_face_text(), table);
  face::Face f(table);
  face::FaceOutput out;
  face::FaceInputs in;
  game::GameEvent events[game::kMaxEventsPerTick];
  for (auto& e : events) {
    e.kind = game::EventKind::kPeriodEnded;
    e.result = game::Result::kNegative;
  }
  std::int64_t k = 0;
  for (auto _ : state) {
    in.now = core::time_from_ns(k * 20'000'000);
    in.state = static_cast<game::State>(k / 500 % 4);
    in.person_present = true;
    in.person_distance_m = static_cast<double>(k % 300) / 100.0;
    // A full event list on every tick: the worst case of the scan.
    in.events =
        state.range(0) != 0 ? std::span<const game::GameEvent>(events) : std::span<const game::GameEvent>();
    f.step(in, out);
    benchmark::DoNotOptimize(out);
    ++k;
  }
}
BENCHMARK(BM_FaceStep)->Arg(0)->Arg(1);

void BM_HeadShow(benchmark::State& state) {
  const std::string path = "/tmp/robogame-bench-head-" + std::to_string(::getpid()) + ".sock";
  std::string error;
  auto chip = rig::EmulatedHead::listen(path, error);
  hal::head::HeadParams p;
  p.device = "unix:" + path;
  hal::head::HeadDisplay head(p);
  if (!chip || !head.open()) {
    state.SkipWithError("no emulated head");
    return;
  }
  face::Bitmap b{};
  std::uint16_t k = 0;
  for (auto _ : state) {
    b[k % face::kHeight] = k;
    benchmark::DoNotOptimize(head.show(b));
    ++k;
    if (k % 64 == 0) {
      state.PauseTiming();
      chip->step();  // the rig's side, not timed
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_HeadShow);

}  // namespace

BENCHMARK_MAIN();
