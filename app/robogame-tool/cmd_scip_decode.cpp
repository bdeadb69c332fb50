// robogame-tool scip-decode FILE: decodes a raw capture of the sensor-to-host direction of a SCIP 2.0 link
// and prints one JSON object per reply. Rejected and truncated replies carry an "error" field; decoding goes
// on after them. A summary goes to stderr.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "app/files/regular_file.hpp"
#include "app/json/scip_reply_json.hpp"
#include "app/robogame-tool/command.hpp"
#include "firmware/protocol/scip/decoder.hpp"

namespace robogame::tool {
namespace {

namespace scip = protocol::scip;

constexpr const char* kDescription =
    "One JSON object per reply: echo, command, status, status_class, timestamp, info (VV/PP/II "
    "key/values,\n"
    "  info_warnings lists keys with a bad checksum), and for scans first_step, last_step, cluster, "
    "remaining,\n"
    "  ranges (raw millimetres; values below 20 are the sensor's error codes). A reply rejected by a "
    "checksum\n"
    "  or cut short has \"error\" (and \"error_line\", 0 = echo). Exit 0 when the file was read, 1 when "
    "not.";

void print_reply(const scip::Reply& r, std::string& out) {
  out = json::json_text(json::scip_reply_json(r));
  out += '\n';
  std::fputs(out.c_str(), stdout);
}

int run_scip_decode(const std::string& path) {
  std::FILE* in = stdin;
  if (path != "-") {
    // A named capture must be a regular file: a FIFO would block, /dev/zero never end. A live stream
    // comes through standard input ("-").
    const files::OpenedFile opened = files::open_regular_file(path);
    in = opened.fd >= 0 ? ::fdopen(opened.fd, "rb") : nullptr;
    if (in == nullptr) {
      const std::string cause = opened.fd >= 0 ? std::strerror(errno) : opened.cause;
      if (opened.fd >= 0) {
        ::close(opened.fd);
      }
      std::fprintf(stderr, "scip-decode: cannot open '%s': %s%s%s\n", path.c_str(),
                   opened.wrong_kind ? "it is " : "", cause.c_str(),
                   opened.wrong_kind ? " (read a stream from standard input with -)" : "");
      return 1;
    }
  }
  scip::Decoder decoder;
  std::vector<char> buf(65536);
  std::string line;
  bool read_error = false;
  int read_errno = 0;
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
      read_errno = errno;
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
    std::fprintf(stderr, "scip-decode: read error on '%s': %s\n", path.c_str(), std::strerror(read_errno));
    return 1;
  }
  return 0;
}

CommandRun setup_scip_decode(CLI::App& command) {
  auto path = std::make_shared<std::string>();
  command.footer(kDescription);
  command.add_option("FILE", *path, "the capture; - reads stdin")->required();
  return [path] { return run_scip_decode(*path); };
}

const CommandRegistration kRegistration{
    {"scip-decode", "decode a raw SCIP 2.0 capture (sensor to host) into one JSON object per reply",
     setup_scip_decode}};

}  // namespace
}  // namespace robogame::tool
