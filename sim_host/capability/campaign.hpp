// Level 3 campaigns beyond one process: a campaign is a list of independent jobs (one per
// failure case, direction and seed; level3.hpp). `plan` writes the list (plan.csv, with a hash
// of what the jobs depend on), `run --shard k/n` runs every job whose id % n == k - 1 and writes
// level3_shard_k_of_n.csv, `merge` combines the shard files into per-case results (idempotent:
// a job found twice must agree; refuses shard files of another plan and a plan with jobs
// missing). `local` does all three with one child process per core; `plan` also writes a Slurm
// job-array script that runs the shards on a cluster.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim_host/capability/level3.hpp"
#include "sim_host/capability/study_inputs.hpp"

namespace dp::capability {

struct Plan {
  std::string study_file;
  /// The failure cases planned, by name (empty: all of the study's). Part of the hash.
  std::vector<std::string> case_names;
  std::uint64_t hash = 0;  ///< FNV-1a over the study, its template and the job list
  std::vector<Level3Job> jobs;
  std::vector<int> level1_numbers;  ///< per job: its case's static number at its direction
};

/// The jobs of a study (cases x directions x seeds, in that order) with their Level 1 numbers;
/// `case_names` non-empty: only those cases (each must be one of the study's: false and
/// `error` otherwise). O(cases x directions x (Level 1 search + seeds)).
bool make_plan(const StudyInputs& in, const std::vector<std::string>& case_names, Plan& plan,
               std::string& error);
/// All cases (the study's cases are always valid).
Plan make_plan(const StudyInputs& in);

/// plan.csv; the Slurm script (slurm_array.sh, `shards` array tasks, running `program`).
bool write_plan(const std::string& dir, const Plan& plan, std::size_t shards,
                const std::string& program, std::string& error);
plant::LoadResult<Plan> read_plan(const std::string& path);

/// Runs the shard's jobs and writes DIR/level3_shard_k_of_n.csv (a line per finished job,
/// flushed, so a killed shard keeps what it finished). Progress on stderr unless quiet.
bool run_shard(const StudyInputs& in, const Plan& plan, std::size_t k, std::size_t n,
               const std::string& dir, bool quiet, std::string& error);

/// What a merged campaign cost (from the shard files; wall time is each job's own).
struct CampaignTotals {
  std::size_t jobs = 0;
  std::size_t runs = 0;
  double simulated_s = 0.0;
  double job_wall_s = 0.0;  ///< sum over the jobs (one core's time)
};

/// Reads every DIR/level3_shard_*.csv, checks them against the plan, writes
/// DIR/level3_<case>.csv, DIR/level3_cases.csv and DIR/level3_summary.md. O(jobs x log jobs).
bool merge_shards(const StudyInputs& in, const Plan& plan, const std::string& dir,
                  std::string& error, CampaignTotals* totals = nullptr);

}  // namespace dp::capability
