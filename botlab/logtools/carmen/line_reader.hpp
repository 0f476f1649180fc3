#pragma once
// Lines of a text file that may be gzip-compressed (read through zlib, which passes plain files
// through unchanged, so the format is recognised by its bytes, not by the file's name).
//
// The policy on damage:
//  - A file that cannot be opened, or a compressed stream that is corrupt (bad deflate data or
//    a CRC mismatch, zlib's Z_DATA_ERROR), throws InputError: corrupt data cannot be trusted,
//    so nothing is read from it.
//  - A compressed stream that ends early (zlib's "unexpected end of file") is a truncation:
//    every complete line before it is returned, the partial line after the last newline is
//    returned flagged `truncated`, and truncated() is true.
//  - A plain or complete file whose last line has no newline returns that line flagged
//    `unterminated` (the caller decides whether a complete-looking line is kept).
#include <cstdint>
#include <string>

namespace botlab::carmen {

struct TextLine {
  std::string text;           // without the '\n' (and a trailing '\r' removed)
  int number = 0;             // 1-based
  bool unterminated = false;  // the file ends inside this line (no '\n' after it)
  bool truncated = false;     // ... because the compressed stream was cut short
};

class LineReader {
 public:
  explicit LineReader(const std::string& path);  // throws InputError when it cannot be opened
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // The next line, or false at the end. Throws InputError on corrupt compressed data.
  bool next(TextLine& line);

  bool compressed() const { return compressed_; }
  bool truncated() const { return truncated_; }
  uint64_t bytes_read() const { return bytes_read_; }  // uncompressed bytes delivered
  const std::string& path() const { return path_; }

 private:
  bool fill();  // reads more bytes into buffer_; false at the end of the stream

  std::string path_;
  void* file_ = nullptr;  // gzFile
  bool compressed_ = false;
  bool truncated_ = false;
  bool at_end_ = false;
  std::string buffer_;
  std::size_t start_ = 0;  // first unread byte of buffer_
  int line_number_ = 0;
  uint64_t bytes_read_ = 0;
};

}  // namespace botlab::carmen
