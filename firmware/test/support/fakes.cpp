#include "support/fakes.h"

#include <cmath>

namespace fs::test {

std::vector<std::string> FakeConsole::takeLines() {
  std::vector<std::string> lines;
  size_t start = 0;
  for (;;) {
    const size_t end = output.find("\r\n", start);
    if (end == std::string::npos) break;
    lines.push_back(output.substr(start, end - start));
    start = end + 2;
  }
  output.erase(0, start);
  return lines;
}

void FakeStepper::advance(uint32_t dt_ms) {
  if (pos == target) {
    carry = 0;
    return;
  }
  carry += speed * dt_ms / 1000.0;
  const int32_t steps = static_cast<int32_t>(carry);
  carry -= steps;
  const int64_t dist = static_cast<int64_t>(target) - pos;  // INT32_MIN - pos overflows an i32
  if ((dist < 0 ? -dist : dist) <= steps) {
    pos = target;
  } else {
    pos += dist > 0 ? steps : -steps;
  }
  if (physical() > phys_max) offset = phys_max - pos;
  if (physical() < phys_min) offset = phys_min - pos;
}

void FakePressure::setBottomDepth(double bottom_m) {
  const double sensor_m = bottom_m - config::SENSOR_TO_BOTTOM_M;
  mbar = static_cast<float>(1013.25 + sensor_m * config::WATER_DENSITY_FRESH * config::GRAVITY / 100.0);
}

void FakePressure::setTopDepth(double top_m) {
  setBottomDepth(top_m + config::FLOAT_LENGTH_M);
}

}  // namespace fs::test
