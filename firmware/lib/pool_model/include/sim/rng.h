// Deterministic random numbers for the simulator. Each model owns a stream derived from the scenario
// seed and its own name, so adding draws in one model never shifts another's sequence, and the same
// seed reproduces a run bit for bit on any platform (no std:: distributions, whose output is
// implementation-defined).
#pragma once

#include <cmath>
#include <cstdint>

namespace fs::sim {

class Rng {
 public:
  Rng() : Rng(0, 0) {}
  Rng(uint64_t seed, uint64_t stream) : state_(seed ^ (stream * 0x9E3779B97F4A7C15ULL)) { next(); }

  // splitmix64: tiny, fast, good enough for noise and fault injection.
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0,1)
  bool chance(double p) { return p > 0.0 && uniform() < p; }
  // Standard normal by Box-Muller (both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(6.283185307179586 * u2);
    has_spare_ = true;
    return r * std::cos(6.283185307179586 * u2);
  }
  double normal(double sigma) { return sigma > 0.0 ? sigma * normal() : 0.0; }
  // Exponentially distributed duration with the given mean.
  double exponential(double mean) { return -mean * std::log(1.0 - uniform()); }

 private:
  uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Stable stream ids for the models (FNV-1a of a name).
constexpr uint64_t streamId(const char* name) {
  uint64_t h = 1469598103934665603ULL;
  for (const char* p = name; *p; ++p) h = (h ^ static_cast<uint8_t>(*p)) * 1099511628211ULL;
  return h;
}

}  // namespace fs::sim
