#pragma once
// Status of a storage operation: a code and a message that says what failed and why. Storage never throws
// across the loop boundary; every fallible call returns one of these.

#include <string>
#include <utility>

namespace robogame::store {

enum class StatusCode {
  kOk = 0,
  kIoError,      // the file system refused a read, write, sync or rename (EIO, ENOSPC, EACCES ...)
  kCorrupt,      // the file is not a sound database: failed integrity or row checksum, not a database
  kUnsupported,  // the file was written by a newer schema version than this build knows
  kInvalid,      // the caller passed something the store cannot accept
  kBusy,         // another process holds the write lock (a second service instance)
  kDisabled,     // persistence is off after a failed start-up; nothing is written
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  static Status ok() { return {}; }
  static Status error(StatusCode c, std::string m) { return {c, std::move(m)}; }
  bool is_ok() const { return code == StatusCode::kOk; }
};

// Name of a status code for messages ("io-error", "corrupt", ...). Never fails.
const char* status_code_name(StatusCode code);

}  // namespace robogame::store
