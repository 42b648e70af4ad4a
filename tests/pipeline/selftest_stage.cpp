// exo-selftest: a test-only stage executable that exercises the runner (hashing, early cut-off, interruption,
// failures). Each output's content is a deterministic function of its config (`selftest.<stage>`), its seed and
// (unless `constant`) its inputs; `.h5` outputs are written through the HDF5 store with provenance.
#include <cerrno>
#include <chrono>
#include <fstream>
#include <thread>

#include "io/atomic_file.h"
#include "io/hash.h"
#include "io/hdf5.h"
#include "pipeline/stage.h"

int main(int argc, char** argv) {
  using namespace exo;
  return pipeline::run_stage_main(argc, argv, [](pipeline::StageContext& ctx) {
    const std::string key = "selftest." + ctx.spec().name;
    const Node* cfg = ctx.config().root.find_path(key);
    const Node empty = Node::make_null({}, key);
    const Node& c = cfg ? ctx.section(key) : empty;
    if (c.get_bool("fail", false)) throw std::runtime_error("configured to fail");
    std::string content = c.get_string("value", "") + "\n";
    if (!c.get_bool("constant", false)) {
      for (const auto& [path, hash] : ctx.provenance().input_hashes) content += path + " " + hash + "\n";
      content += "seed " + std::to_string(ctx.seed()) + "\n";
    }
    const double sleep_s = c.get_double("sleep_s", 0);
    const std::string skip = c.get_string("skip_output", "");
    std::vector<std::unique_ptr<io::TempFile>> pending;
    for (const std::string& out : ctx.spec().outputs) {
      if (out == skip) continue;
      const std::string path = ctx.output(out);
      if (out.size() > 3 && out.substr(out.size() - 3) == ".h5") {
        io::H5Writer w(path);
        w.set_provenance(ctx.provenance());
        const std::vector<double> v(content.begin(), content.end());
        w.write_vector("/content", v, "1");
        w.commit();
        continue;
      }
      /* plain outputs are staged as temp files first, published only after the (interruptible) sleep */
      auto t = std::make_unique<io::TempFile>(path);
      std::ofstream f(t->temp(), std::ios::binary);
      f << content;
      f.close();
      if (!f) io::throw_write_error(path, "cannot write " + t->temp(), errno);
      pending.push_back(std::move(t));
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(sleep_s);
    while (std::chrono::steady_clock::now() < until) {
      ctx.throw_if_stopped();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& t : pending) t->commit();
    ctx.add_figure("bytes", static_cast<double>(content.size()));
    ctx.set_summary_line("wrote " + std::to_string(ctx.spec().outputs.size()) + " outputs");
  });
}
