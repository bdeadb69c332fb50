// robogame-tool scip-decode FILE: decodes a raw capture of the sensor-to-host direction of a SCIP 2.0 link
// and prints one JSON object per reply. Rejected and truncated replies carry an "error" field; decoding goes
// on after them. A summary goes to stderr.

#include <cstdio>
#include <string>
#include <vector>

#include "app/json/scip_reply_json.hpp"
#include "app/robogame-tool/command.hpp"
#include "firmware/protocol/scip/decoder.hpp"

namespace robogame::tool {
namespace {

namespace scip = protocol::scip;

constexpr const char* kUsage =
    "usage: robogame-tool scip-decode FILE   (FILE = '-' reads stdin)\n"
    "  One JSON object per reply: echo, command, status, status_class, timestamp, info (VV/PP/II "
    "key/values,\n"
    "  info_warnings lists keys with a bad checksum), and for scans first_step, last_step, cluster, "
    "remaining,\n"
    "  ranges (raw millimetres; values below 20 are the sensor's error codes). A reply rejected by a "
    "checksum\n"
    "  or cut short has \"error\" (and \"error_line\", 0 = echo). Exit 0 when the file was read, 1 when "
    "not.\n";

void print_reply(const scip::Reply& r, std::string& out) {
  out = json::json_text(json::scip_reply_json(r));
  out += '\n';
  std::fputs(out.c_str(), stdout);
}

int run_scip_decode(std::span<const std::string_view> args) {
  if (args.size() != 1 || args[0] == "-h" || args[0] == "--help") {
    std::fputs(kUsage, args.size() == 1 ? stdout : stderr);
    return args.size() == 1 ? 0 : 2;
  }
  const std::string path(args[0]);
  std::FILE* in = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (in == nullptr) {
    std::fprintf(stderr, "scip-decode: cannot open '%s'\n", path.c_str());
    return 1;
  }
  scip::Decoder decoder;
  std::vector<char> buf(65536);
  std::string line;
  bool read_error = false;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), in);
    std::span<const char> rest(buf.data(), n);
    while (!rest.empty()) {
      const auto r = decoder.feed(rest);
      rest = rest.subspan(r.consumed);
      if (r.reply_ready) {
        print_reply(decoder.reply(), line);
      }
    }
    if (n < buf.size()) {
      read_error = std::ferror(in) != 0;
      break;
    }
  }
  if (decoder.finish()) {
    print_reply(decoder.reply(), line);
  }
  if (in != stdin) {
    std::fclose(in);
  }
  const auto& c = decoder.counters();
  std::fprintf(
      stderr,
      "scip-decode: %llu bytes, %llu replies, %llu scans, %llu rejected, %llu garbage bytes, %llu info "
      "warnings\n",
      static_cast<unsigned long long>(c.bytes), static_cast<unsigned long long>(c.replies),
      static_cast<unsigned long long>(c.scans), static_cast<unsigned long long>(c.rejected),
      static_cast<unsigned long long>(c.garbage_bytes), static_cast<unsigned long long>(c.info_warnings));
  if (read_error) {
    std::fprintf(stderr, "scip-decode: read error on '%s'\n", path.c_str());
    return 1;
  }
  return 0;
}

const CommandRegistration kRegistration{
    {"scip-decode", "decode a raw SCIP 2.0 capture (sensor to host) into one JSON object per reply",
     run_scip_decode}};

}  // namespace
}  // namespace robogame::tool
