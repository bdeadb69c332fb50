// robogame-tool scip-decode FILE: decodes a raw capture of the sensor-to-host direction of a SCIP 2.0 link
// and prints one JSON object per reply. Rejected and truncated replies carry an "error" field; decoding goes
// on after them. A summary goes to stderr.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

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

// Appends `s` as a JSON string (bytes >= 0x80 and controls escaped as \u00XX, so any input is valid JSON).
void json_string(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u >= 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void print_reply(const scip::Reply& r, std::string& out) {
  out.clear();
  out += "{\"echo\":";
  json_string(out, r.echo());
  out += ",\"command\":";
  json_string(out, r.command());
  if (r.status_len != 0) {
    out += ",\"status\":";
    json_string(out, r.status());
    out += ",\"status_class\":";
    json_string(out, scip::to_string(r.status_class));
  }
  if (r.has_timestamp) {
    out += ",\"timestamp\":" + std::to_string(r.timestamp);
  }
  if (r.kind == scip::CommandKind::kInfo && r.info_count > 0) {
    out += ",\"info\":{";
    for (std::size_t i = 0; i < r.info_count; ++i) {
      if (i != 0) {
        out += ',';
      }
      json_string(out, r.info[i].key());
      out += ':';
      json_string(out, r.info[i].value());
    }
    out += '}';
    if (r.info_warnings != 0) {
      out += ",\"info_warnings\":[";
      bool first = true;
      for (std::size_t i = 0; i < r.info_count; ++i) {
        if (!r.info[i].checksum_ok) {
          if (!first) {
            out += ',';
          }
          first = false;
          json_string(out, r.info[i].key());
        }
      }
      out += ']';
    }
  }
  if (r.kind == scip::CommandKind::kScan && r.scan.valid) {
    out += ",\"first_step\":" + std::to_string(r.scan.first) +
           ",\"last_step\":" + std::to_string(r.scan.last) + ",\"cluster\":" + std::to_string(r.scan.cluster);
    if (r.scan.has_remaining) {
      out += ",\"remaining\":" + std::to_string(r.scan.remaining);
    }
  }
  if (r.is_scan()) {
    out += ",\"ranges\":[";
    for (std::size_t i = 0; i < r.range_count; ++i) {
      if (i != 0) {
        out += ',';
      }
      out += std::to_string(r.ranges_mm[i]);
    }
    out += ']';
  }
  if (!r.ok()) {
    out += ",\"error\":";
    json_string(out, scip::to_string(r.error));
    out += ",\"error_line\":" + std::to_string(r.error_line);
  }
  out += "}\n";
  std::fputs(out.c_str(), stdout);
}

int run_scip_decode(const std::string& path) {
  std::FILE* in = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (in == nullptr) {
    std::fprintf(stderr, "scip-decode: cannot open '%s': %s\n", path.c_str(), std::strerror(errno));
    return 1;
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
