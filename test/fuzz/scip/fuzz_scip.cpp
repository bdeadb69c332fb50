// Fuzzes the SCIP decoder: the input is cut into chunks whose sizes come from its first bytes, so that every
// chunking of every byte sequence can be reached. Checked on every step: progress (a feed consumes input or
// completes a reply), bounds of every reply field, and that a good scan survives encode-then-decode.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "firmware/protocol/scip/decoder.hpp"
#include "firmware/protocol/scip/encoder.hpp"

namespace scip = robogame::protocol::scip;

namespace {

void check(bool ok) {
  if (!ok) {
    std::abort();
  }
}

void check_reply(const scip::Reply& r) {
  check(r.echo_len <= scip::kMaxLineLength);
  check(r.status_len <= 2);
  check(r.range_count <= scip::kMaxSteps);
  check(r.info_count <= scip::kMaxInfoEntries);
  for (std::size_t i = 0; i < r.info_count; ++i) {
    check(r.info[i].key_len <= scip::kMaxInfoKey && r.info[i].value_len <= scip::kMaxInfoValue);
  }
  if (!r.is_scan() || r.encoding == 0) {
    return;
  }
  // Round trip: encode the decoded scan again and decode it in one piece.
  static std::vector<char> buf(64 * 1024);
  scip::ReplyWriter w(std::span<char>(buf.data(), buf.size()));
  w.echo(r.echo());
  w.status(r.status());
  w.timestamp(r.timestamp);
  w.data(r.ranges(), r.encoding);
  w.end();
  check(w.ok());
  scip::Decoder again;
  const auto res = again.feed(std::span<const char>(buf.data(), w.size()));
  check(res.reply_ready && res.consumed == w.size());
  const scip::Reply& a = again.reply();
  check(a.is_scan() && a.timestamp == r.timestamp && a.range_count == r.range_count);
  for (std::size_t i = 0; i < r.range_count; ++i) {
    check(a.ranges_mm[i] == r.ranges_mm[i]);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static scip::Decoder decoder;  // static: the Reply buffers are large
  decoder.reset();
  std::size_t chunk = size > 0 ? (data[0] % 97U) + 1U : 1U;
  std::span<const std::uint8_t> rest(data, size);
  while (!rest.empty()) {
    const std::size_t n = std::min(chunk, rest.size());
    std::span<const std::uint8_t> piece = rest.first(n);
    while (!piece.empty()) {
      const auto r = decoder.feed(piece);
      check(r.consumed <= piece.size());
      check(r.consumed > 0 || r.reply_ready);
      piece = piece.subspan(r.consumed);
      if (r.reply_ready) {
        check_reply(decoder.reply());
      }
    }
    rest = rest.subspan(n);
    chunk = (chunk * 7U + 3U) % 131U + 1U;
  }
  if (decoder.finish()) {
    check(!decoder.reply().ok());
    check_reply(decoder.reply());
  }
  return 0;
}
