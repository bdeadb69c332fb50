#include "app/recordings/line_reader.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "app/files/regular_file.hpp"

namespace robogame::recordings {

namespace {

constexpr std::size_t kBufferBytes = 64 * 1024;
// Far above any line of a recording (a scan of 1088 beams is about 10 kB), and a bound on what one line of
// a file that is no recording (a binary file, a file of zeros) can take of the memory.
constexpr std::size_t kMaxLineBytes = 1024 * 1024;

// What went wrong in zlib's words, without the file name zlib puts in front of its messages.
std::string zlib_cause(gzFile file, const std::string& path, int& code) {
  const char* message = gzerror(file, &code);
  if (code == Z_ERRNO) {
    return std::strerror(errno);
  }
  std::string text = message != nullptr ? message : "";
  const std::string prefix = path + ": ";
  if (text.compare(0, prefix.size(), prefix) == 0) {
    text.erase(0, prefix.size());
  }
  if (code == Z_BUF_ERROR) {
    // The input ended inside the compressed stream: cut short, or damaged so that it reads as unfinished.
    return "truncated or corrupt gzip data (" + text + ")";
  }
  if (code == Z_DATA_ERROR) {
    return "corrupt gzip data (" + text + ")";
  }
  return text;
}

}  // namespace

LineReader::~LineReader() {
  close();
}

void LineReader::close() {
  if (file_ != nullptr) {
    gzclose(file_);
    file_ = nullptr;
  }
  begin_ = 0;
  end_ = 0;
}

bool LineReader::open(const std::string& path, std::string& error) {
  close();
  path_ = path;
  failed_ = false;
  line_number_ = 0;
  // Only regular files: a FIFO would block the reader for ever, /dev/zero would never end.
  const files::OpenedFile opened = files::open_regular_file(path);
  if (opened.fd < 0) {
    error = "cannot open '" + path + "': " + (opened.wrong_kind ? "it is " : "") + opened.cause;
    return false;
  }
  // zlib reads a file that is not gzip data as it is, so one handle serves plain and compressed files.
  file_ = gzdopen(opened.fd, "rb");
  if (file_ == nullptr) {
    ::close(opened.fd);
    error = "cannot open '" + path + "': out of memory";
    return false;
  }
  // gzdirect looks at the first bytes: a ".gz" that is not gzip data (empty, cut to a byte, or never
  // compressed) would otherwise be read as text and fail later with a puzzling parse error.
  if (path.ends_with(".gz") && gzdirect(file_) == 1) {
    close();
    error = "'" + path + "' is not gzip data (empty, truncated, or not compressed)";
    return false;
  }
  buffer_.resize(kBufferBytes);
  return true;
}

bool LineReader::next(std::string& line, std::string& error) {
  error.clear();
  line.clear();
  if (file_ == nullptr) {
    if (!failed_) {
      error = "no file open";
    }
    return false;
  }
  bool read_any = false;
  for (;;) {
    if (begin_ < end_) {
      const char* start = buffer_.data() + begin_;
      const std::size_t available = end_ - begin_;
      const auto* newline = static_cast<const char*>(std::memchr(start, '\n', available));
      if (newline != nullptr) {
        const auto length = static_cast<std::size_t>(newline - start);
        line.append(start, length);
        begin_ += length + 1;
        break;
      }
      line.append(start, available);
      begin_ = end_;
      read_any = true;
      if (line.size() > kMaxLineBytes) {
        error = path_ + ": line " + std::to_string(line_number_ + 1) + " is longer than " +
                std::to_string(kMaxLineBytes) + " bytes (not a text recording?)";
        line.clear();
        failed_ = true;
        close();
        return false;
      }
    }
    const int got = gzread(file_, buffer_.data(), static_cast<unsigned>(buffer_.size()));
    if (got > 0) {
      begin_ = 0;
      end_ = static_cast<std::size_t>(got);
      continue;
    }
    // gzread reports truncated input as the end of the file: only gzerror tells them apart.
    int code = Z_OK;
    const std::string cause = zlib_cause(file_, path_, code);
    if (got < 0 || code != Z_OK) {
      error = path_ + ": reading line " + std::to_string(line_number_ + 1) + ": " + cause;
      line.clear();
      failed_ = true;
      close();
      return false;
    }
    if (!read_any) {
      return false;  // the end of the file
    }
    break;  // the last line has no line end
  }
  if (!line.empty() && line.back() == '\r') {
    line.pop_back();
  }
  ++line_number_;
  return true;
}

}  // namespace robogame::recordings
