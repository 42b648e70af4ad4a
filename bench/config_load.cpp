// bench_config_load: seconds to parse one YAML map of n keys (`k<i>: <i>`) and to load a pipeline file of n stages
// (a chain of pairs: every odd stage reads its predecessor's output), n = 2,500 ... 40,000, with the ratio to the
// previous n. The reader checks duplicate keys against a sorted index and the run order is Kahn's algorithm over a
// heap (both O(n log n)); with a linear Node::find per key, 20,000 keys took 2.7 s, and the run order rescanned
// the stages after each placement (O(n²)).
//
//   bench_config_load [--max N]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "io/yaml.h"
#include "pipeline/config.h"

namespace {

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  long max_n = 40000;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--max") == 0) max_n = std::atol(argv[i + 1]);
  const std::string file = (std::filesystem::temp_directory_path() / "bench_config_load.yaml").string();
  double previous_map = 0, previous_stages = 0;
  std::printf("%8s %12s %8s %12s %8s\n", "n", "map keys s", "ratio", "stages s", "ratio");
  for (long n = 2500; n <= max_n; n *= 2) {
    std::string map, stages = "seed: 1\nstages:\n";
    for (long i = 0; i < n; ++i) {
      map += "k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
      stages += "  s" + std::to_string(i) + ":\n    cmd: exo-selftest\n    outputs: [o.txt]\n";
      if (i % 2 == 1) stages += "    inputs: [s" + std::to_string(i - 1) + "/o.txt]\n";
    }
    std::size_t keys = 0, placed = 0;
    const double m = seconds([&] { keys = exo::io::parse_yaml(map, "bench.yaml").size(); });
    std::ofstream(file) << stages;
    exo::pipeline::LoadOptions o;
    o.config_file = file;
    const double s = seconds([&] { placed = exo::pipeline::load_pipeline_config(o).stages.size(); });
    if (keys != static_cast<std::size_t>(n) || placed != static_cast<std::size_t>(n)) return 1;
    std::printf("%8ld %12.4f %8.2f %12.4f %8.2f\n", n, m, previous_map > 0 ? m / previous_map : 0.0, s,
                previous_stages > 0 ? s / previous_stages : 0.0);
    previous_map = m;
    previous_stages = s;
  }
  std::filesystem::remove(file);
  return 0;
}
