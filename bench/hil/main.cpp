// HIL tick cost (issue 17): what ESPA pays per loop for running float-sim's plant on the board.
// Drives the real HilPool (lib/float_app's HIL code on lib/pool_model's plant, nothing
// re-implemented) through a contact-rich piston trace — heavy to the floor, light up under the ice,
// trimmed holds — at 1, 5 and 10 plant steps per tick (a 1-ms and a 5-ms loop, and the cap
// HilPool::kMaxStepsPerTick of a stalled one), and reports per tick and per step:
//   - host wall time, the distribution over every tick (p50/p90/p99/max);
//   - host user-space instructions retired (perf_event_open), when the kernel lets us count them;
//   - an ESP32 estimate from a host proxy: the LX6 has no double FPU, so each double operation is a
//     libgcc soft-float call of tens of cycles where the host retires about one per cycle; the
//     estimate prices each host cycle (or counted instruction) at kLx6CyclesPerHostCycle cycles of
//     the 240 MHz core — deliberately pessimistic (much of the work is not floating point);
//   - fixed memory: sizeof the pool, and heap allocations after construction (must be 0).
// Writes bench/out/hil.json (or argv[1]) and prints a table. Not a test: no timing assertion.
#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "alloc_count.h"
#include "config.h"
#include "hil_pool.h"

namespace {

constexpr double kLx6Hz = 240e6;
constexpr double kLx6CyclesPerHostCycle = 100.0;  // a libgcc soft-float double op on Xtensa: tens of cycles

// The host's clock (first "cpu MHz" of /proc/cpuinfo), 0 when unknown.
double hostHz() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("cpu MHz", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos) return std::atof(line.c_str() + colon + 1) * 1e6;
  }
  return 0;
}

class InstructionCounter {
 public:
  InstructionCounter() {
    perf_event_attr attr{};
    attr.type = PERF_TYPE_HARDWARE;
    attr.size = sizeof attr;
    attr.config = PERF_COUNT_HW_INSTRUCTIONS;
    attr.disabled = 1;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    fd_ = static_cast<int>(syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
  }
  ~InstructionCounter() {
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  void start() {
    ioctl(fd_, PERF_EVENT_IOC_RESET, 0);
    ioctl(fd_, PERF_EVENT_IOC_ENABLE, 0);
  }
  long long stop() {
    ioctl(fd_, PERF_EVENT_IOC_DISABLE, 0);
    long long n = 0;
    if (read(fd_, &n, sizeof n) != sizeof n) return -1;
    return n;
  }

 private:
  int fd_ = -1;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

// The piston trace: (u, seconds) legs, as a mission and a recovery move the syringe.
struct Leg {
  float u;
  double seconds;
};
const Leg kTrace[] = {{0.95f, 40}, {0.52f, 60}, {0.0f, 60}, {0.45f, 60}, {0.9f, 60}, {0.3f, 40}, {0.0f, 40}};

struct Result {
  uint32_t steps_per_tick;
  size_t ticks;
  double ns_p50, ns_p90, ns_p99, ns_max, ns_mean;
  double instr_per_step;  // < 0: not available
  double host_cycles_per_tick_p50;
  double esp32_us_per_tick_p50, esp32_us_per_tick_p99;
  size_t contacts;
  uint32_t lag_ms;
};

Result run(fs::espa::HilPool& pool, InstructionCounter& counter, uint32_t steps_per_tick, long& allocations,
           double host_hz) {
  using Clock = std::chrono::steady_clock;
  pool.configure(fs::espa::HilConfig{});
  uint32_t now = 1000;
  pool.start(now, 1013.25f);
  pool.release();
  std::vector<double> ns;
  ns.reserve(400000);
  const long allocations_before = heapAllocations();
  long long instructions = 0;
  uint64_t steps = 0;
  for (const Leg& leg : kTrace) {
    const int32_t pos = fs::config::uToMotorPos(leg.u);
    const size_t ticks = static_cast<size_t>(leg.seconds * 1000.0 / steps_per_tick);
    for (size_t i = 0; i < ticks; ++i) {
      now += steps_per_tick;
      if (counter.ok()) counter.start();
      const auto t0 = Clock::now();
      pool.advance(now, pos);
      const double mbar = pool.samplePressureMbar();  // what the Bar02 gate reads each sample
      const auto t1 = Clock::now();
      if (counter.ok()) instructions += counter.stop();
      if (mbar < 0) std::abort();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      steps += steps_per_tick;
    }
  }
  pool.stop();
  allocations += heapAllocations() - allocations_before;
  Result r{};
  r.steps_per_tick = steps_per_tick;
  r.ticks = ns.size();
  r.ns_p50 = percentile(ns, 0.5);
  r.ns_p90 = percentile(ns, 0.9);
  r.ns_p99 = percentile(ns, 0.99);
  r.ns_max = percentile(ns, 1.0);
  double sum = 0;
  for (double x : ns) sum += x;
  r.ns_mean = sum / static_cast<double>(ns.size());
  r.instr_per_step =
      counter.ok() && steps > 0 ? static_cast<double>(instructions) / static_cast<double>(steps) : -1;
  // Counted instructions when the kernel gives them, else host cycles from the wall time.
  r.host_cycles_per_tick_p50 = r.ns_p50 * 1e-9 * host_hz;
  const double per_tick =
      r.instr_per_step > 0 ? r.instr_per_step * steps_per_tick : r.host_cycles_per_tick_p50;
  const double scale = per_tick > 0 && r.ns_p50 > 0 ? per_tick / r.ns_p50 : 0;  // host units per ns
  r.esp32_us_per_tick_p50 = per_tick * kLx6CyclesPerHostCycle / kLx6Hz * 1e6;
  r.esp32_us_per_tick_p99 = r.ns_p99 * scale * kLx6CyclesPerHostCycle / kLx6Hz * 1e6;
  r.contacts = pool.plant().contacts().size();
  r.lag_ms = pool.lagMs();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : HIL_BENCH_DEFAULT_OUT;
  static fs::espa::HilPool pool;  // constructed once, as at ESPA's boot
  InstructionCounter counter;
  const double host_hz = hostHz();
  std::vector<Result> results;
  results.reserve(3);
  // Only the pool's own work counts: run() allocates its timing buffer before and outside it.
  long allocations = 0;
  for (uint32_t spt : {1u, 5u, fs::espa::HilPool::kMaxStepsPerTick})
    results.push_back(run(pool, counter, spt, allocations, host_hz));

  std::printf("HIL tick cost (HilPool::advance + one Bar02 sample), %s\n",
              counter.ok() ? "instructions counted" : "instruction counter unavailable");
  std::printf("host clock %.0f MHz; ESP32 estimate: host cycles x %.0f LX6 cycles at 240 MHz\n",
              host_hz / 1e6, kLx6CyclesPerHostCycle);
  std::printf("%6s %8s %9s %9s %9s %9s %12s %14s %14s\n", "steps", "ticks", "p50 ns", "p90 ns", "p99 ns",
              "max ns", "instr/step", "ESP32 p50 us", "ESP32 p99 us");
  for (const Result& r : results)
    std::printf("%6u %8zu %9.0f %9.0f %9.0f %9.0f %12.0f %14.0f %14.0f\n", r.steps_per_tick, r.ticks,
                r.ns_p50, r.ns_p90, r.ns_p99, r.ns_max, r.instr_per_step, r.esp32_us_per_tick_p50,
                r.esp32_us_per_tick_p99);
  std::printf("sizeof(HilPool) %zu B, heap allocations after construction: %ld\n", sizeof(fs::espa::HilPool),
              allocations);

  std::ofstream f(out);
  f << "{\n  \"what\": \"HIL tick cost on the host: HilPool::advance (float-sim's plant, 1-ms steps) plus "
       "one "
       "Bar02 sample per tick, over a contact-rich piston trace\",\n";
  f << "  \"instruction_counter\": " << (counter.ok() ? "true" : "false") << ",\n";
  f << "  \"host_clock_mhz\": " << host_hz / 1e6 << ",\n";
  f << "  \"esp32_estimate_assumption\": \"each host cycle (or counted instruction) priced as one soft-float "
       "double op on the 240 MHz LX6 at "
    << kLx6CyclesPerHostCycle << " cycles (pessimistic: much of the work is not floating point)\",\n";
  f << "  \"max_steps_per_tick\": " << fs::espa::HilPool::kMaxStepsPerTick << ",\n";
  f << "  \"sizeof_hil_pool_bytes\": " << sizeof(fs::espa::HilPool) << ",\n";
  f << "  \"sizeof_plant_bytes\": " << sizeof(fs::sim::Plant) << ",\n";
  f << "  \"max_contacts\": " << fs::sim::ContactLog::kMaxContacts << ",\n";
  f << "  \"heap_allocations_after_construction\": " << allocations << ",\n";
  f << "  \"runs\": [\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const Result& r = results[i];
    char line[600];
    std::snprintf(
        line, sizeof line,
        "    {\"steps_per_tick\": %u, \"ticks\": %zu, \"host_ns_per_tick\": {\"p50\": %.0f, \"p90\": %.0f, "
        "\"p99\": %.0f, \"max\": %.0f, \"mean\": %.1f}, \"host_ns_per_step_p50\": %.1f, "
        "\"instructions_per_step\": %.1f, \"host_cycles_per_tick_p50\": %.0f, "
        "\"esp32_us_per_tick_estimate\": {\"p50\": %.0f, \"p99\": %.0f}, \"contacts\": %zu, "
        "\"lag_ms\": %u}%s\n",
        r.steps_per_tick, r.ticks, r.ns_p50, r.ns_p90, r.ns_p99, r.ns_max, r.ns_mean,
        r.ns_p50 / r.steps_per_tick, r.instr_per_step, r.host_cycles_per_tick_p50, r.esp32_us_per_tick_p50,
        r.esp32_us_per_tick_p99, r.contacts, r.lag_ms, i + 1 < results.size() ? "," : "");
    f << line;
  }
  f << "  ]\n}\n";
  std::printf("wrote %s\n", out.c_str());
  return allocations == 0 ? 0 : 1;
}
