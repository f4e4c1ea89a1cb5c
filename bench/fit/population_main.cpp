// fit_population: the bench-fit's hidden floats, drawn by bench/control's population (every range of
// docs/physics.md §3, the same floats bench-control flies), printed as JSON lines, one float each:
//   {"index":I,"scenario":{...float-sim scenario...},"config":["CASCADE_SET ...",...],"drawn":{...}}
// The station-side bench (bench/fit/fit_bench.py) flies them in float-sim and fits what it logs.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "nlohmann/json.hpp"
#include "population.h"

int main(int argc, char** argv) {
  unsigned seed = 1, first = 0, count = 50;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const unsigned v = static_cast<unsigned>(std::strtoul(argv[i + 1], nullptr, 10));
    if (a == "--seed") {
      seed = v;
    } else if (a == "--first") {
      first = v;
    } else if (a == "--count") {
      count = v;
    } else {
      std::cerr << "usage: fit_population [--seed N] [--first I] [--count N]\n";
      return 2;
    }
  }
  for (unsigned i = first; i < first + count; ++i) {
    const fs::bench::FloatCase f = fs::bench::drawFloat(seed, i);
    nlohmann::json drawn = nlohmann::json::object();
    for (const fs::bench::Drawn& d : f.drawn) drawn[d.name] = d.value;
    nlohmann::json line = {{"index", i},
                           {"scenario", nlohmann::json::parse(fs::sim::scenarioToJson(f.scenario))},
                           {"config", f.config},
                           {"drawn", drawn}};
    std::cout << line.dump() << "\n";
  }
  return 0;
}
