#include "botlab/logtools/carmen/line_reader.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "botlab/common/input_error.hpp"

namespace botlab::carmen {

namespace {
constexpr unsigned kChunkBytes = 1u << 16;
gzFile as_gz(void* f) { return static_cast<gzFile>(f); }
}  // namespace

LineReader::LineReader(const std::string& path) : path_(path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, std::string("cannot open for reading: ") + std::strerror(errno));
  gzbuffer(f, kChunkBytes);
  file_ = f;
  // gzdirect() is only reliable after the first read; fill() sets compressed_.
}

LineReader::~LineReader() {
  if (file_) gzclose(as_gz(file_));
}

bool LineReader::fill() {
  if (at_end_) return false;
  if (start_ > 0) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  const std::size_t old_size = buffer_.size();
  buffer_.resize(old_size + kChunkBytes);
  const int n = gzread(as_gz(file_), buffer_.data() + old_size, kChunkBytes);
  compressed_ = gzdirect(as_gz(file_)) == 0;
  if (n < 0) {
    buffer_.resize(old_size);
    int errnum = 0;
    const char* message = gzerror(as_gz(file_), &errnum);
    if (errnum == Z_BUF_ERROR) {  // the compressed stream ends before its trailer
      truncated_ = true;
      at_end_ = true;
      return false;
    }
    throw InputError(path_, line_number_ + 1,
                     std::string("corrupt compressed data (zlib: ") + (message ? message : "unknown error") +
                         "); nothing from this file is converted");
  }
  buffer_.resize(old_size + static_cast<std::size_t>(n));
  bytes_read_ += static_cast<uint64_t>(n);
  if (n == 0) {
    // zlib reports a stream cut short at the end of the input as Z_BUF_ERROR on the next call.
    int errnum = 0;
    gzerror(as_gz(file_), &errnum);
    if (errnum == Z_BUF_ERROR) truncated_ = true;
    at_end_ = true;
    return false;
  }
  return true;
}

bool LineReader::next(TextLine& line) {
  for (;;) {
    const std::size_t newline = buffer_.find('\n', start_);
    if (newline != std::string::npos) {
      line.text.assign(buffer_, start_, newline - start_);
      start_ = newline + 1;
      line.unterminated = false;
      line.truncated = false;
      break;
    }
    if (!fill()) {
      if (start_ >= buffer_.size()) return false;
      line.text.assign(buffer_, start_, std::string::npos);
      start_ = buffer_.size();
      line.unterminated = true;
      line.truncated = truncated_;
      break;
    }
  }
  if (!line.text.empty() && line.text.back() == '\r') line.text.pop_back();
  line.number = ++line_number_;
  return true;
}

}  // namespace botlab::carmen
