// Level 3 campaigns (sim_host/capability/campaign.hpp) on a small study (data/campaign_small.toml:
// the paper ship, two beam directions, intact and one tunnel lost, 400 s runs): one shard and two
// shards merge to the same files, merging is idempotent and refuses another plan's results,
// missing jobs and disagreeing duplicates, the plan round-trips through plan.csv and its hash
// follows what the jobs depend on; and the verdicts' sanity: a failure never above intact,
// Level 3 never above Level 1, nor above Level 1 within the controller's limits plus one.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim_host/capability/campaign.hpp"
#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level1_report.hpp"
#include "sim_host/capability/study_inputs.hpp"

namespace dp::capability {
namespace {

namespace fs = std::filesystem;

std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

// Where the dp_number field (the 6th) of the shard line starting with `prefix` begins.
std::size_t dp_number_at(const std::string& shard, const std::string& prefix) {
  std::size_t p = shard.find("\n" + prefix);
  if (p == std::string::npos) return p;
  ++p;
  for (int f = 0; f < 5; ++f) p = shard.find(',', p) + 1;
  return p;
}

std::string fresh_dir(const std::string& name) {
  // Per process: two runs of this binary at once never share a directory.
  const fs::path d =
      fs::path(::testing::TempDir()) / ("dp_campaign_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

class Campaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = load_study_inputs(std::string(DP_CAPABILITY_TEST_DATA_DIR) + "/campaign_small.toml");
    ASSERT_TRUE(r.ok()) << r.error().message();
    in_ = new StudyInputs(std::move(r).value());
    plan_ = new Plan(make_plan(*in_));
    one_ = fresh_dir("one");
    two_ = fresh_dir("two");
    std::string e;
    ASSERT_TRUE(run_shard(*in_, *plan_, 1, 1, one_, true, e)) << e;
    ASSERT_TRUE(merge_shards(*in_, *plan_, one_, e)) << e;
    ASSERT_TRUE(run_shard(*in_, *plan_, 1, 2, two_, true, e)) << e;
    ASSERT_TRUE(run_shard(*in_, *plan_, 2, 2, two_, true, e)) << e;
    ASSERT_TRUE(merge_shards(*in_, *plan_, two_, e)) << e;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(::testing::TempDir(), ec)) {
      if (e.path().filename().string().rfind("dp_campaign_" + std::to_string(::getpid()) + "_",
                                             0) == 0) {
        fs::remove_all(e.path(), ec);
      }
    }
    delete plan_;
    delete in_;
  }
  // A copy of the two-shard directory's shard files, to tamper with.
  static std::string copy_of_two(const std::string& name) {
    const std::string d = fresh_dir(name);
    for (const auto& e : fs::directory_iterator(two_)) {
      if (e.path().filename().string().rfind("level3_shard_", 0) == 0) {
        fs::copy_file(e.path(), fs::path(d) / e.path().filename());
      }
    }
    return d;
  }
  static inline StudyInputs* in_ = nullptr;
  static inline Plan* plan_ = nullptr;
  static inline std::string one_, two_;
};

TEST_F(Campaign, PlanIsCasesTimesDirectionsTimesSeeds) {
  ASSERT_EQ(in_->cases.size(), 2U);
  ASSERT_EQ(plan_->jobs.size(), 2U * 2U * 1U);
  for (std::size_t j = 0; j < plan_->jobs.size(); ++j) EXPECT_EQ(plan_->jobs[j].id, j);
  EXPECT_EQ(plan_->jobs[1].direction_deg, 270.0);
  EXPECT_EQ(plan_->jobs[2].case_index, 1U);
}

TEST_F(Campaign, PlanRoundTripsAndItsHashFollowsTheJobs) {
  const std::string d = fresh_dir("plan");
  std::string e;
  ASSERT_TRUE(write_plan(d, *plan_, 3, "/usr/bin/dp-capability", e)) << e;
  auto back = read_plan(d + "/plan.csv");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(back.value().hash, plan_->hash);
  EXPECT_EQ(back.value().study_file, plan_->study_file);
  ASSERT_EQ(back.value().jobs.size(), plan_->jobs.size());
  for (std::size_t j = 0; j < plan_->jobs.size(); ++j) {
    EXPECT_EQ(back.value().jobs[j].direction_deg, plan_->jobs[j].direction_deg);
    EXPECT_EQ(back.value().level1_numbers[j], plan_->level1_numbers[j]);
  }
  const std::string slurm = text(d + "/slurm_array.sh");
  EXPECT_NE(slurm.find("#SBATCH --array=1-3"), std::string::npos) << slurm;
  EXPECT_NE(slurm.find("--shard \"${SLURM_ARRAY_TASK_ID}/3\""), std::string::npos) << slurm;

  StudyInputs other = *in_;
  other.study.level3.seeds = {1, 2};
  const Plan p2 = make_plan(other);
  EXPECT_EQ(p2.jobs.size(), 8U);
  EXPECT_NE(p2.hash, plan_->hash);
  EXPECT_EQ(make_plan(*in_).hash, plan_->hash);  // deterministic

  std::ofstream(d + "/bad.csv") << "id,case\n1,2\n";
  auto bad = read_plan(d + "/bad.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message().find("not a dp-capability plan"), std::string::npos);
}

TEST_F(Campaign, PlanOfSomeCasesKeepsTheirIndicesAndRoundTrips) {
  Plan p;
  std::string e;
  ASSERT_TRUE(make_plan(*in_, {"stern tunnel 1 lost"}, p, e)) << e;
  ASSERT_EQ(p.jobs.size(), 2U);
  EXPECT_EQ(p.jobs[0].case_index, 1U);
  EXPECT_EQ(p.jobs[0].id, 0U);
  EXPECT_NE(p.hash, plan_->hash);
  const std::string d = fresh_dir("some");
  ASSERT_TRUE(write_plan(d, p, 1, "dp-capability", e)) << e;
  auto back = read_plan(d + "/plan.csv");
  ASSERT_TRUE(back.ok()) << back.error().message();
  ASSERT_EQ(back.value().case_names, p.case_names);
  Plan again;
  ASSERT_TRUE(make_plan(*in_, back.value().case_names, again, e)) << e;
  EXPECT_EQ(again.hash, back.value().hash);
  EXPECT_FALSE(make_plan(*in_, {"no such case"}, p, e));
  EXPECT_NE(e.find("no failure case \"no such case\""), std::string::npos) << e;
}

TEST_F(Campaign, OneShardAndTwoShardsMergeToTheSameFiles) {
  int compared = 0;
  for (const auto& e : fs::directory_iterator(one_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("level3_shard_", 0) == 0) continue;
    ASSERT_TRUE(fs::exists(fs::path(two_) / name)) << name;
    EXPECT_EQ(text(e.path()), text(fs::path(two_) / name)) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 2 + 2);  // level3_<case>.csv x 2, level3_cases.csv, level3_summary.md
}

TEST_F(Campaign, MergeIsIdempotentAndAcceptsAgreeingDuplicates) {
  const std::string d = copy_of_two("dup");
  fs::copy_file(fs::path(one_) / "level3_shard_1_of_1.csv",
                fs::path(d) / "level3_shard_1_of_1.csv");
  std::string e;
  ASSERT_TRUE(merge_shards(*in_, *plan_, d, e)) << e;
  ASSERT_TRUE(merge_shards(*in_, *plan_, d, e)) << e;
  EXPECT_EQ(text(fs::path(d) / "level3_cases.csv"), text(fs::path(one_) / "level3_cases.csv"));
  EXPECT_EQ(text(fs::path(d) / "level3_intact.csv"), text(fs::path(one_) / "level3_intact.csv"));
}

TEST_F(Campaign, MergeRefusesAnotherPlansResults) {
  const std::string d = copy_of_two("other");
  StudyInputs other = *in_;
  other.study.level3.seeds = {1, 2};
  std::string e;
  EXPECT_FALSE(merge_shards(other, make_plan(other), d, e));
  EXPECT_NE(e.find("of another plan"), std::string::npos) << e;
}

TEST_F(Campaign, MergeRefusesMissingJobs) {
  const std::string d = copy_of_two("missing");
  fs::remove(fs::path(d) / "level3_shard_2_of_2.csv");
  std::string e;
  EXPECT_FALSE(merge_shards(*in_, *plan_, d, e));
  EXPECT_NE(e.find("jobs without a result: 1 3"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(fs::path(d) / "level3_summary.md"));
  const std::string empty = fresh_dir("empty");
  EXPECT_FALSE(merge_shards(*in_, *plan_, empty, e));
  EXPECT_NE(e.find("no level3_shard_"), std::string::npos) << e;
}

TEST_F(Campaign, MergeRefusesDisagreeingDuplicates) {
  const std::string d = copy_of_two("disagree");
  // job 0 again with another verdict (its DP number field changed)
  std::string one = text(fs::path(one_) / "level3_shard_1_of_1.csv");
  const std::size_t field = dp_number_at(one, "0,0,90,1,");
  ASSERT_NE(field, std::string::npos) << one;
  one[field] = one[field] == '9' ? '8' : static_cast<char>(one[field] + 1);
  std::ofstream(fs::path(d) / "level3_shard_9_of_9.csv") << one;
  std::string e;
  EXPECT_FALSE(merge_shards(*in_, *plan_, d, e));
  EXPECT_NE(e.find("job 0 disagrees"), std::string::npos) << e;
}

// A failure case that held more than intact (its own bisection) is reported at intact's number,
// with its own number and the flag in its CSV.
TEST_F(Campaign, FailureAboveIntactIsCappedAndSaidSo) {
  const std::string d = copy_of_two("capped");
  const fs::path shard = fs::path(d) / "level3_shard_1_of_2.csv";  // jobs 0 and 2
  std::string t = text(shard);
  const std::size_t at2 = dp_number_at(t, "2,1,90,1,");  // stern tunnel 1 lost, 90 deg
  const std::size_t at0 = dp_number_at(t, "0,0,90,1,");  // intact, 90 deg
  ASSERT_NE(at2, std::string::npos) << t;
  ASSERT_NE(at0, std::string::npos) << t;
  const int intact = std::stoi(t.substr(at0));
  const std::size_t field = at2;
  t.replace(field, t.find(',', field) - field, std::to_string(intact + 1));
  std::ofstream(shard) << t;
  std::string e;
  ASSERT_TRUE(merge_shards(*in_, *plan_, d, e)) << e;
  std::ifstream f(fs::path(d) / "level3_stern_tunnel_1_lost.csv");
  std::string head, row;
  ASSERT_TRUE(std::getline(f, head));
  EXPECT_EQ(head.rfind("direction_deg,dp_number,own_dp_number,capped_by_intact,", 0), 0U) << head;
  ASSERT_TRUE(std::getline(f, row));
  EXPECT_EQ(row.rfind("90," + std::to_string(intact) + "," + std::to_string(intact + 1) + ",1,", 0),
            0U)
      << row;
  const std::string md = text(fs::path(d) / "level3_summary.md");
  EXPECT_NE(
      md.find("| stern tunnel 1 lost | " + std::to_string(intact) + " (90 deg) | 5 | 0 | 1 |"),
      std::string::npos)
      << md;
}

// Level 1 of the same case and direction bounds Level 3: the thrusters' static capability from
// above (the search tries one above it: a pass there is a dynamic capability above the static
// one, and needs an explanation), and with the controller's generalized force limits (the
// firmware's law saturates there) within one number.
TEST_F(Campaign, VerdictsAreBoundedByLevel1AndFailuresByIntact) {
  const Level1Analysis l1(in_->hydrodynamics, in_->allocator, in_->study, in_->controller_limits);
  auto number = [&](std::size_t c, double d) {
    std::ifstream f(fs::path(one_) / ("level3_" + case_slug(in_->cases[c].name) + ".csv"));
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
      if (std::stod(line.substr(0, line.find(','))) == d) {
        return std::stoi(line.substr(line.find(',') + 1));
      }
    }
    ADD_FAILURE() << "no direction " << d;
    return -1;
  };
  for (std::size_t c = 0; c < in_->cases.size(); ++c) {
    const Level1Result r1 = l1.run(in_->cases[c]);
    for (const Level1Point& p : r1.points) {
      const int n3 = number(c, p.direction_deg);
      SCOPED_TRACE(in_->cases[c].name + " from " + std::to_string(p.direction_deg) + " deg");
      EXPECT_GE(n3, 1);  // DP 1 (1.5 m/s wind, Hs 0.1 m, 0.25 m/s current): held by every case here
      EXPECT_LE(n3, p.dp_number);
      EXPECT_LE(n3, p.dp_number_within_limits + 1);
      EXPECT_LE(n3, number(0, p.direction_deg));
    }
  }
}

}  // namespace
}  // namespace dp::capability
