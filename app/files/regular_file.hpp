#pragma once
// Reading a whole input file that a user names (--config, --scene, [head] frames) without trusting it to be
// a small regular file: /dev/zero would grow memory without bound, a FIFO would block the reader forever.

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace robogame::files {

// The caps of the inputs read this way: far above any real file, far below what would hurt.
inline constexpr std::size_t kMaxConfigBytes = 1024 * 1024;        // robogame.toml, rig configurations
inline constexpr std::size_t kMaxSceneBytes = 4 * 1024 * 1024;     // robogame-sim scene files
inline constexpr std::size_t kMaxFaceFileBytes = 1024 * 1024;      // the head's face file
inline constexpr std::size_t kMaxLegModelBytes = 4 * 1024 * 1024;  // the leg classifier (about 160 kB)

// Reads all of `path` into `text` when it is a regular file (symbolic links followed) of at most
// `max_bytes`. Never blocks on a FIFO or device: those are refused before they are read. Returns false with
// `error` saying what is wrong with the `what` ("configuration file"), without the path: "the configuration
// file is a FIFO, not a regular file", "... is larger than 1048576 bytes", "cannot read the configuration
// file: No such file or directory"; `text` is then empty. Never throws.
bool read_regular_file(const std::string& path, std::string_view what, std::size_t max_bytes,
                       std::string& text, std::string& error);

// What a file of this st_mode is, for messages: "a regular file", "a directory", "a symbolic link" (from
// lstat), "a FIFO", "a character device", "a block device", "a socket". Never fails.
const char* file_kind(mode_t mode);

// A descriptor opened by open_regular_file, or why there is none.
struct OpenedFile {
  int fd = -1;              // blocking, close-on-exec; the caller closes it
  bool wrong_kind = false;  // the path exists but is no regular file
  std::string cause;        // when fd < 0: strerror's text, or "a FIFO, not a regular file" and the like
};

// Opens `path` for reading when it is a regular file (symbolic links followed), for readers that stream a
// file of any size (recordings, captures). Never blocks on a FIFO or device: those are refused before they
// are opened. Never throws.
OpenedFile open_regular_file(const std::string& path);

}  // namespace robogame::files
