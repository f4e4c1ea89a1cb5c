// Shared helpers of the libFuzzer targets: invariant checks that abort with a reason (so libFuzzer
// saves the input), a small JSON checker for the packets, and the canonical USB line of a frame.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "float_common.h"
#include "protocol/params.h"

namespace fs::fuzz {

// Aborts with the broken invariant: ASan prints the stack, libFuzzer writes the reproducer.
#define FUZZ_CHECK(cond, ...)                                                                 \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "\nINVARIANT BROKEN at %s:%d: %s\n  ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                                      \
      std::fprintf(stderr, "\n");                                                             \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

// A defect already reported to its owner (firmware/fuzz/crashes/<name>) can be tolerated by name
// through FS_FUZZ_TOLERATE=name1,name2 so a long run keeps exploring past it. The reproducer's own
// ctest runs without it and stays red until the owner fixes the code.
bool tolerated(const char* defect);

// True when `text` is exactly one JSON object (RFC 8259 syntax, nesting depth <= 16).
bool isJsonObject(const char* text, size_t len);

// True when `text` holds no byte that would split or corrupt one USB line ('\r', '\n', NUL within
// the length, other control characters).
bool isOneLine(const char* text, size_t len);

// The USB line ESPB would need to produce `frame` for `spec` ("SYRINGE_SET 0.5 10"); empty when a
// parameter cannot be written as a token ESPB accepts (e.g. a text with characters outside the set).
std::string canonicalLine(const CommandSpec& spec, const CommandFrame& frame);

}  // namespace fs::fuzz
