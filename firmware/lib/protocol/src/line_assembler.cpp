#include "protocol/line_assembler.h"

namespace fs::protocol {

bool LineAssembler::push(char c) {
  if (complete_) {
    complete_ = false;
    total_ = 0;
    buf_[0] = '\0';
  }
  if (c == '\n' || c == '\r') {
    complete_ = true;
    return true;
  }
  if (total_ + 1 < kCap) {
    buf_[total_] = c;
    buf_[total_ + 1] = '\0';
  }
  if (total_ < static_cast<size_t>(-1)) ++total_;
  return false;
}

}  // namespace fs::protocol
