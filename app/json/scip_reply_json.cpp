#include "app/json/scip_reply_json.hpp"

#include <string>

namespace robogame::json {

namespace scip = protocol::scip;

Object scip_reply_json(const scip::Reply& r) {
  Object out;
  out["echo"] = std::string(r.echo());
  out["command"] = std::string(r.command());
  if (r.status_len != 0) {
    out["status"] = std::string(r.status());
    out["status_class"] = std::string(scip::to_string(r.status_class));
  }
  if (r.has_timestamp) {
    out["timestamp"] = r.timestamp;
  }
  if (r.kind == scip::CommandKind::kInfo && r.info_count > 0) {
    Object info = Object::object();
    Object warnings = Object::array();
    for (std::size_t i = 0; i < r.info_count; ++i) {
      info[std::string(r.info[i].key())] = std::string(r.info[i].value());
      if (!r.info[i].checksum_ok) {
        warnings.push_back(std::string(r.info[i].key()));
      }
    }
    out["info"] = std::move(info);
    if (r.info_warnings != 0) {
      out["info_warnings"] = std::move(warnings);
    }
  }
  if (r.kind == scip::CommandKind::kScan && r.scan.valid) {
    out["first_step"] = r.scan.first;
    out["last_step"] = r.scan.last;
    out["cluster"] = r.scan.cluster;
    if (r.scan.has_remaining) {
      out["remaining"] = r.scan.remaining;
    }
  }
  if (r.is_scan()) {
    Object ranges = Object::array();
    for (std::size_t i = 0; i < r.range_count; ++i) {
      ranges.push_back(r.ranges_mm[i]);
    }
    out["ranges"] = std::move(ranges);
  }
  if (!r.ok()) {
    out["error"] = std::string(scip::to_string(r.error));
    out["error_line"] = r.error_line;
  }
  return out;
}

}  // namespace robogame::json
