// Reading and range-checking command parameters inside a CommandFrame (ESPA side).
#pragma once

#include <cstddef>
#include <cstdint>

#include "float_common.h"

namespace fs::protocol {

// Kind name as used in the protocol JSON and error messages: f32, i32, u16, u64, text.
const char* kindName(ParamKind kind);

// The numeric value of a parameter (text parameters give their length).
double paramValue(const CommandFrame& frame, const ParamSpec& param);

// Copies a text parameter (NUL-terminated, at most cap-1 chars).
void paramText(const CommandFrame& frame, const ParamSpec& param, char* out, size_t cap);

// Stores a value into the frame slot of its kind (numbers already type-checked by the caller).
void setParam(CommandFrame& frame, const ParamSpec& param, double value);
void setTextParam(CommandFrame& frame, const ParamSpec& param, const char* text, size_t len);

// True when every parameter lies inside the table's [min, max] and every text parameter is made
// of A-Z a-z 0-9 _ - only. Otherwise false and `err` holds e.g. "SYRINGE_SET u=1.5 outside [0, 1]".
bool checkParamRanges(const CommandFrame& frame, const CommandSpec& spec, char* err, size_t cap);

// Shortest decimal form that reads back to the same double ("0.05", "1.5", "65535").
void formatNumber(double value, char* out, size_t cap);
// Same for a float: the shortest form that reads back to the same float ("0.1", not 0.100000001).
void formatFloat(float value, char* out, size_t cap);

}  // namespace fs::protocol
