// dp-capability: DP capability analysis (sim_host/capability/README.md).
//   dp-capability level1 STUDY --out DIR            static capability (DNV-ST-0111 Level 1)
//   dp-capability plan STUDY --out DIR [--shards N] [--case NAME]...  Level 3 job list, Slurm
//                                                   job-array script (--case: only those cases)
//   dp-capability run --plan DIR/plan.csv --shard K/N --out DIR   one share of the jobs
//   dp-capability merge --plan DIR/plan.csv --out DIR             combine the shards
//   dp-capability local STUDY --out DIR [--jobs N] [--case NAME]...  plan, N processes, merge
// level1 writes DIR/level1_<case>.csv, level1_cases.csv and summary.md (plots:
// sim_host/scripts/capability_plot.py DIR); merge writes level3_<case>.csv, level3_cases.csv
// and level3_summary.md. Exit codes: 0 ok, 1 run, merge or write failed, 2 bad arguments or a
// refused study or plan (file, field and reason on stderr).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "sim_host/capability/campaign.hpp"
#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level1_report.hpp"
#include "sim_host/capability/study_inputs.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

const char* const kUsage =
    "usage: dp-capability level1 STUDY --out DIR |\n"
    "       plan STUDY --out DIR [--shards N] [--case NAME]... |\n"
    "       run --plan PLAN --shard K/N --out DIR | merge --plan PLAN --out DIR |\n"
    "       local STUDY --out DIR [--jobs N] [--case NAME]...   [--quiet]\n";

int refuse(const std::string& what, const dp::plant::LoadError& e) {
  std::fprintf(stderr, "dp-capability: %s refused: %s\n", what.c_str(), e.message().c_str());
  return 2;
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "dp-capability: %s\n", msg.c_str());
  return 1;
}

int run_level1(const dp::capability::StudyInputs& in, const std::string& out, bool quiet) {
  const dp::capability::Level1Analysis analysis(in.hydrodynamics, in.allocator, in.study,
                                                in.controller_limits);
  if (!analysis.ok()) {
    return fail("the package's allocator config is refused");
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
  if (!dp::capability::write_level1_report(out, in, analysis.criterion(), results, error)) {
    return fail(error);
  }
  if (!quiet) {
    for (const auto& r : results) {
      int lo = 99;
      for (const auto& p : r.points) {
        lo = std::min(lo, p.dp_number);
      }
      std::printf("%-28s lowest DP number %d\n", r.failure.name.c_str(), lo);
    }
    std::printf("dp-capability: wrote %s/summary.md\n", out.c_str());
  }
  return 0;
}

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("dp-capability") : p.string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string study_path, out_dir, plan_path, shard_text;
  std::vector<std::string> case_names;
  long shards = 0, jobs = 0;
  bool quiet = false;
  CLI::App app{"dp-capability: DP capability analysis (DNV-ST-0111 Level 1 and Level 3)",
               "dp-capability"};
  app.require_subcommand(1);
  auto add_common = [&](CLI::App* c) {
    c->add_option("--out", out_dir, "output directory")->required();
    c->add_flag("--quiet", quiet, "no progress lines");
  };
  CLI::App* level1 = app.add_subcommand("level1", "static capability, every direction and case");
  level1->add_option("STUDY", study_path, "study TOML (sim_host/capability/README.md)")->required();
  add_common(level1);
  CLI::App* plan = app.add_subcommand("plan", "write the Level 3 job list and a Slurm script");
  plan->add_option("STUDY", study_path, "study TOML")->required();
  plan->add_option("--shards", shards, "array tasks of the Slurm script (default: one per job)")
      ->check(dp::cli::integer_in(1, 100000));
  plan->add_option("--case", case_names, "only this failure case (repeatable; default: all)");
  add_common(plan);
  CLI::App* run = app.add_subcommand("run", "run one shard of a plan");
  run->add_option("--plan", plan_path, "plan.csv of dp-capability plan")->required();
  run->add_option("--shard", shard_text, "K/N: the jobs whose id % N == K - 1")->required();
  add_common(run);
  CLI::App* merge = app.add_subcommand("merge", "combine a plan's shard results");
  merge->add_option("--plan", plan_path, "plan.csv")->required();
  add_common(merge);
  CLI::App* local = app.add_subcommand("local", "plan, run the shards on this machine, merge");
  local->add_option("STUDY", study_path, "study TOML")->required();
  local->add_option("--jobs", jobs, "parallel shard processes (default: the cores)")
      ->check(dp::cli::integer_in(1, 256));
  local->add_option("--case", case_names, "only this failure case (repeatable; default: all)");
  add_common(local);
  app.footer(
      "Exit status: 0 ok, 1 run, merge or write failed, 2 bad arguments or a refused "
      "study or plan.");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }

  // run and merge read the study the plan names; the others name it themselves.
  dp::capability::Plan the_plan;
  if (!plan_path.empty()) {
    auto p = dp::capability::read_plan(plan_path);
    if (!p.ok()) {
      return refuse("plan", p.error());
    }
    the_plan = std::move(p).value();
    study_path = the_plan.study_file;
  }
  auto inputs = dp::capability::load_study_inputs(study_path);
  if (!inputs.ok()) {
    return refuse("study", inputs.error());
  }
  const dp::capability::StudyInputs& in = inputs.value();
  std::string error;

  if (level1->parsed()) {
    return run_level1(in, out_dir, quiet);
  }

  dp::capability::Plan again;
  if (!plan_path.empty() && (!dp::capability::make_plan(in, the_plan.case_names, again, error) ||
                             again.hash != the_plan.hash)) {
    std::fprintf(stderr,
                 "dp-capability: plan refused: %s: the study, its template or its Level 1 "
                 "numbers changed since the plan was made (plan again)%s%s\n",
                 plan_path.c_str(), error.empty() ? "" : ": ", error.c_str());
    return 2;
  }
  if (plan->parsed() || local->parsed()) {
    if (!in.study.level3.given) {
      return refuse("study", {in.study.file, "level3", "missing table (no Level 3 settings)"});
    }
    if (!dp::capability::make_plan(in, case_names, the_plan, error)) {
      std::fprintf(stderr, "dp-capability: --case refused: %s\n", error.c_str());
      return 2;
    }
    const std::size_t n =
        local->parsed()
            ? static_cast<std::size_t>(jobs > 0 ? jobs
                                                : std::max(1U, std::thread::hardware_concurrency()))
            : static_cast<std::size_t>(shards > 0 ? shards
                                                  : static_cast<long>(the_plan.jobs.size()));
    if (!dp::capability::write_plan(out_dir, the_plan, n, self_path(), error)) {
      return fail(error);
    }
    if (!quiet) {
      std::fprintf(stderr,
                   "dp-capability: plan of %zu jobs in %s/plan.csv (Slurm: %s/slurm_array.sh)\n",
                   the_plan.jobs.size(), out_dir.c_str(), out_dir.c_str());
    }
    if (plan->parsed()) {
      return 0;
    }
    // local: one child process per shard, then merge.
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(out_dir, ec)) {
      if (e.path().filename().string().rfind("level3_shard_", 0) == 0) {
        std::filesystem::remove(e.path(), ec);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::string self = self_path();
    const std::string plan_file = out_dir + "/plan.csv";
    std::vector<pid_t> pids;
    for (std::size_t k = 1; k <= n; ++k) {
      const std::string shard = std::to_string(k) + "/" + std::to_string(n);
      std::vector<std::string> args{self,      "run", "--plan", plan_file,
                                    "--shard", shard, "--out",  out_dir};
      if (quiet) {
        args.emplace_back("--quiet");
      }
      std::vector<char*> cargs;
      cargs.reserve(args.size() + 1U);
      for (auto& a : args) {
        cargs.push_back(a.data());
      }
      cargs.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, cargs.data(), environ) != 0) {
        return fail("cannot start " + self);
      }
      pids.push_back(pid);
    }
    int failed = 0;
    for (const pid_t pid : pids) {
      int status = 0;
      if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        ++failed;
      }
    }
    if (failed > 0) {
      return fail(std::to_string(failed) + " shard process(es) failed");
    }
    dp::capability::CampaignTotals tot;
    if (!dp::capability::merge_shards(in, the_plan, out_dir, error, &tot)) {
      return fail(error);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The cost line (README, speed): always printed, --quiet or not.
    std::printf(
        "dp-capability: %zu jobs, %zu runs, %.1f h simulated in %.1f s wall with %zu processes: "
        "%.3f jobs/s, %.1f s per job on one core, %.0f simulated s per wall s\n",
        tot.jobs, tot.runs, tot.simulated_s / 3600.0, wall, n, static_cast<double>(tot.jobs) / wall,
        tot.job_wall_s / static_cast<double>(tot.jobs), tot.simulated_s / wall);
    if (!quiet) {
      std::printf("dp-capability: wrote %s/level3_summary.md\n", out_dir.c_str());
    }
    return 0;
  }
  if (run->parsed()) {
    const auto slash = shard_text.find('/');
    long k = 0, n = 0;
    if (slash == std::string::npos || !dp::cli::parse_integer(shard_text.substr(0, slash), k) ||
        !dp::cli::parse_integer(shard_text.substr(slash + 1), n) || n < 1 || k < 1 || k > n) {
      std::fprintf(stderr, "dp-capability: --shard: \"%s\" is not K/N with 1 <= K <= N\n%s",
                   shard_text.c_str(), kUsage);
      return 2;
    }
    if (!dp::capability::run_shard(in, the_plan, static_cast<std::size_t>(k),
                                   static_cast<std::size_t>(n), out_dir, quiet, error)) {
      return fail(error);
    }
    return 0;
  }
  if (!dp::capability::merge_shards(in, the_plan, out_dir, error)) {
    return fail(error);
  }
  if (!quiet) {
    std::printf("dp-capability: wrote %s/level3_summary.md\n", out_dir.c_str());
  }
  return 0;
}
