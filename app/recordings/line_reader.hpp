#pragma once
// Reading a text file line by line, plain or gzip-compressed, for every reader of recordings and labels
// (the test data in test/data/laser is stored as .gz to keep the repository small).

#include <cstddef>
#include <string>
#include <vector>

struct gzFile_s;  // zlib's file handle, kept out of this header

namespace robogame::recordings {

// A file whose name ends in ".gz" must be gzip data and is decompressed while it is read; any other file
// is read as it is (or decompressed too, should it hold gzip data). Lines may end in "\n" or "\r\n"; the
// last line needs no line end.
class LineReader {
 public:
  LineReader() = default;
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  ~LineReader();

  // Opens `path` (closing any file open before). Returns false with `error` naming the file and the cause.
  bool open(const std::string& path, std::string& error);
  // Reads the next line without its line end into `line`. Returns false at the end of the file (error
  // empty) or when the file cannot be read on - truncated or corrupt gzip data, an I/O error - with
  // `error` naming the file and the line; then failed() is true and later calls return false, error empty.
  bool next(std::string& line, std::string& error);
  void close();

  bool is_open() const { return file_ != nullptr; }
  bool failed() const { return failed_; }
  // Lines read so far: the number of the line next() returned last.
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

 private:
  gzFile_s* file_ = nullptr;
  std::string path_;
  std::vector<char> buffer_;  // decompressed bytes not yet handed out are [begin_, end_)
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool failed_ = false;
  int line_number_ = 0;
};

}  // namespace robogame::recordings
