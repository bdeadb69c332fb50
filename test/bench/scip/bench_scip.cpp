// Decoding one full URG-04LX MD scan (682 steps, 3-character encoding): ns per scan and MB/s.
//   cmake --preset release && cmake --build --preset release --target bench_scip
//   build/release/test/bench/scip/bench_scip

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "firmware/protocol/scip/decoder.hpp"
#include "firmware/protocol/scip/encoder.hpp"

namespace scip = robogame::protocol::scip;

namespace {

std::string md_scan() {
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::uint32_t> dist(20, 5600);
  std::vector<std::uint32_t> ranges(682);
  for (auto& r : ranges) {
    r = dist(rng);
  }
  std::string buf(8192, '\0');
  scip::ReplyWriter w(std::span<char>(buf.data(), buf.size()));
  w.echo("MD0044072501000");
  w.status("99");
  w.timestamp(123456);
  w.data(ranges, 3);
  w.end();
  buf.resize(w.size());
  return buf;
}

void decode_md_scan(benchmark::State& state) {
  const std::string scan = md_scan();
  const auto chunk = static_cast<std::size_t>(state.range(0));
  scip::Decoder decoder;
  for (auto _ : state) {
    std::span<const char> rest(scan.data(), scan.size());
    while (!rest.empty()) {
      const auto r = decoder.feed(rest.first(std::min(chunk, rest.size())));
      rest = rest.subspan(r.consumed);
    }
    benchmark::DoNotOptimize(decoder.reply().ranges_mm[681]);
  }
  if (!decoder.reply().is_scan()) {
    state.SkipWithError("the scan did not decode");
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * scan.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["bytes_per_scan"] = static_cast<double>(scan.size());
}

}  // namespace

// Whole scan in one feed (one read), and in 64-byte pieces (USB full-speed packets).
BENCHMARK(decode_md_scan)->Arg(4096)->Arg(64);
BENCHMARK_MAIN();
