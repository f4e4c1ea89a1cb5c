// Collects a byte stream into lines ending at '\n' or '\r' (so "\r\n" gives one line and one
// empty line, which the parser ignores). A line longer than the buffer is reported as overflowed
// once it ends, never silently cut into pieces.
#pragma once

#include <cstddef>

namespace fs::protocol {

class LineAssembler {
 public:
  static constexpr size_t kCap = 128;

  // Feeds one byte; returns true when a line is complete (then read line()/length()/overflowed()).
  bool push(char c);
  const char* line() const { return buf_; }
  size_t length() const { return total_; }  // full length, even when overflowed
  bool overflowed() const { return total_ >= kCap; }

 private:
  char buf_[kCap] = {};
  size_t total_ = 0;
  bool complete_ = false;
};

}  // namespace fs::protocol
