// bench_config_load: seconds to parse one YAML map of n keys (`k<i>: <i>`), n = 2,500 ... 40,000,
// and the ratio to the previous n. The reader checks duplicate keys against a sorted index (O(n log
// n)); with a linear Node::find per key it was O(n²): 20,000 keys took 2.7 s and every doubling
// quadrupled the time.
//
//   bench_config_load [--max N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/yaml.h"

int main(int argc, char** argv) {
  long max_n = 40000;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--max") == 0) max_n = std::atol(argv[i + 1]);
  double previous = 0;
  std::printf("%8s %10s %8s\n", "keys", "seconds", "ratio");
  for (long n = 2500; n <= max_n; n *= 2) {
    std::string text;
    for (long i = 0; i < n; ++i) text += "k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
    const auto t0 = std::chrono::steady_clock::now();
    const exo::Node node = exo::io::parse_yaml(text, "bench.yaml");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (node.size() != static_cast<std::size_t>(n)) return 1;
    std::printf("%8ld %10.4f %8s\n", n, s,
                previous > 0 ? std::to_string(s / previous).substr(0, 5).c_str() : "");
    previous = s;
  }
  return 0;
}
