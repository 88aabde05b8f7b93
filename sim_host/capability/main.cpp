// dp-capability level1 STUDY.toml --out DIR [--quiet]
// DP capability analysis (sim_host/capability/README.md). level1: the DNV-ST-0111 Level 1 static
// capability of the study's vessel for every direction and failure case; writes
// DIR/level1_<case>.csv, DIR/level1_cases.csv and DIR/summary.md (plots:
// sim_host/scripts/capability_plot.py DIR). Exit codes: 0 ok, 1 run or write failed, 2 bad
// arguments or a refused study (file, field and reason on stderr).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level1_report.hpp"
#include "sim_host/capability/study_inputs.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {
const char* const kUsage = "usage: dp-capability level1 STUDY.toml --out DIR [--quiet]\n";
}  // namespace

int main(int argc, char** argv) {
  std::string study_path, out_dir;
  bool quiet = false;
  CLI::App app{"dp-capability: DP capability analysis (DNV-ST-0111 Level 1)", "dp-capability"};
  app.require_subcommand(1);
  CLI::App* level1 = app.add_subcommand("level1", "static capability, every direction and case");
  level1->add_option("STUDY", study_path, "study TOML (sim_host/capability/README.md)")->required();
  level1->add_option("--out", out_dir, "output directory")->required();
  level1->add_flag("--quiet", quiet, "no progress lines");
  app.footer("Exit status: 0 ok, 1 run or write failed, 2 bad arguments or a refused study.");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) return rc;

  auto inputs = dp::capability::load_study_inputs(study_path);
  if (!inputs.ok()) {
    std::fprintf(stderr, "dp-capability: study refused: %s\n", inputs.error().message().c_str());
    return 2;
  }
  const dp::capability::StudyInputs& in = inputs.value();
  const dp::capability::Level1Analysis analysis(in.hydrodynamics, in.allocator, in.study);
  if (!analysis.ok()) {
    std::fprintf(stderr, "dp-capability: the package's allocator config is refused\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<dp::capability::Level1Result> results;
  for (std::size_t k = 0; k < in.cases.size(); ++k) {
    results.push_back(analysis.run(in.cases[k]));
    if (!quiet) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left =
          el / static_cast<double>(k + 1) * static_cast<double>(in.cases.size() - k - 1);
      std::fprintf(stderr, "dp-capability: level1 %zu/%zu cases (%s), %.1f s, about %.1f s left\n",
                   k + 1, in.cases.size(), in.cases[k].name.c_str(), el, left);
    }
  }
  std::string error;
  if (!dp::capability::write_level1_report(out_dir, in, analysis.criterion(), results, error)) {
    std::fprintf(stderr, "dp-capability: %s\n", error.c_str());
    return 1;
  }
  if (!quiet) {
    for (const auto& r : results) {
      int lo = 99;
      for (const auto& p : r.points) lo = std::min(lo, p.dp_number);
      std::printf("%-28s lowest DP number %d\n", r.failure.name.c_str(), lo);
    }
    std::printf("dp-capability: wrote %s/summary.md\n", out_dir.c_str());
  }
  return 0;
}
