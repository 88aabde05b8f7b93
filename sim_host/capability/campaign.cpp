#include "sim_host/capability/campaign.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level1_report.hpp"

namespace dp::capability {
namespace {

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string hex(std::uint64_t v) {
  std::array<char, 20> b{};
  std::snprintf(b.data(), b.size(), "%016llx", static_cast<unsigned long long>(v));
  return b.data();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// One result line of a shard file; the merge compares all but its last field (the wall time).
std::string result_line(const Level3Result& r) {
  std::ostringstream o;
  std::array<char, 256> b{};
  std::snprintf(b.data(), b.size(), "%zu,%zu,%g,%llu,%d,%d,%d,%.3f,%.3f,%.3f,%.4f,%zu,%.0f",
                r.job.id, r.job.case_index, r.job.direction_deg,
                static_cast<unsigned long long>(r.job.seed), r.level1_number, r.dp_number,
                r.above_level1 ? 1 : 0, r.at.footprint_m, r.at.heading_deg, r.at.transient_m,
                r.at.peak_utilisation, r.trials.size(), r.simulated_s);
  o << b.data() << ",";
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const Level3Trial& t = r.trials[i];
    const char* verdict = "lost";
    if (t.pass) {
      verdict = "pass";
    } else if (t.stayed_in_dp) {
      verdict = "fail";
    }
    std::snprintf(b.data(), b.size(), "%s%d:%s:%.2f:%.2f:%.2f", i > 0 ? ";" : "", t.dp_number,
                  verdict, t.footprint_m, t.heading_deg, t.transient_m);
    o << b.data();
  }
  std::snprintf(b.data(), b.size(), ",%.2f", r.wall_s);
  o << b.data();
  return o.str();
}

constexpr const char* kResultHeader =
    "id,case_index,direction_deg,seed,level1_number,dp_number,above_level1,footprint_m,"
    "heading_deg,transient_m,peak_utilisation,runs,simulated_s,trials,wall_s";

}  // namespace

bool make_plan(const StudyInputs& in, const std::vector<std::string>& case_names, Plan& p,
               std::string& error) {
  p = Plan{};
  p.study_file = in.study.file;
  p.case_names = case_names;
  std::vector<bool> planned(in.cases.size(), case_names.empty());
  for (const std::string& name : case_names) {
    std::size_t c = 0;
    while (c < in.cases.size() && in.cases[c].name != name) {
      ++c;
    }
    if (c == in.cases.size()) {
      error = "no failure case \"" + name + "\" in " + in.study.file;
      return false;
    }
    planned[c] = true;
  }
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study);
  std::uint64_t h = 1469598103934665603ULL;
  h = fnv1a(h, file_text(in.study.file));
  h = fnv1a(h, file_text(in.study.level3.scenario_file));
  for (const std::string& name : case_names) {
    h = fnv1a(h, name + ";");
  }
  std::size_t id = 0;
  for (std::size_t c = 0; c < in.cases.size(); ++c) {
    if (!planned[c]) {
      continue;
    }
    const Level1Result r1 = l1.run(in.cases[c]);
    for (std::size_t d = 0; d < in.study.directions_deg.size(); ++d) {
      for (const std::uint64_t seed : in.study.level3.seeds) {
        p.jobs.push_back(Level3Job{id++, c, in.study.directions_deg[d], seed});
        p.level1_numbers.push_back(r1.points[d].dp_number);
      }
    }
  }
  for (std::size_t j = 0; j < p.jobs.size(); ++j) {
    std::array<char, 96> b{};
    std::snprintf(b.data(), b.size(), "%zu,%zu,%g,%llu,%d;", p.jobs[j].id, p.jobs[j].case_index,
                  p.jobs[j].direction_deg, static_cast<unsigned long long>(p.jobs[j].seed),
                  p.level1_numbers[j]);
    h = fnv1a(h, b.data());
  }
  p.hash = h;
  return true;
}

Plan make_plan(const StudyInputs& in) {
  Plan p;
  std::string unused;
  (void)make_plan(in, {}, p, unused);  // every case of the study: never refused
  return p;
}

bool write_plan(const std::string& dir, const Plan& plan, std::size_t shards,
                const std::string& program, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": " + ec.message();
    return false;
  }
  std::ofstream f(dir + "/plan.csv");
  f << "# dp-capability plan 1\n# study " << plan.study_file << "\n";
  if (!plan.case_names.empty()) {
    f << "# cases";
    for (const std::string& c : plan.case_names) {
      f << " " << c << ";";
    }
    f << "\n";
  }
  f << "# hash " << hex(plan.hash) << "\nid,case_index,direction_deg,seed,level1_number\n";
  for (std::size_t j = 0; j < plan.jobs.size(); ++j) {
    f << plan.jobs[j].id << "," << plan.jobs[j].case_index << "," << plan.jobs[j].direction_deg
      << "," << plan.jobs[j].seed << "," << plan.level1_numbers[j] << "\n";
  }
  const std::string abs_dir = std::filesystem::absolute(dir).lexically_normal().string();
  std::ofstream s(dir + "/slurm_array.sh");
  s << "#!/bin/bash\n"
       "# Slurm job array of this plan (dp-capability plan): one array task per shard.\n"
       "#   sbatch --wait "
    << abs_dir << "/slurm_array.sh && " << program << " merge --plan " << abs_dir
    << "/plan.csv --out " << abs_dir << "\n"
    << "#SBATCH --job-name=dp-capability\n#SBATCH --array=1-" << shards << "\n"
    << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output=" << abs_dir
    << "/slurm-%A_%a.out\nexec " << program << " run --plan " << abs_dir
    << "/plan.csv --shard \"${SLURM_ARRAY_TASK_ID}/" << shards << "\" --out " << abs_dir
    << " --quiet\n";
  if (!f || !s) {
    error = dir + ": write failed";
    return false;
  }
  std::filesystem::permissions(dir + "/slurm_array.sh", std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add, ec);
  return true;
}

plant::LoadResult<Plan> read_plan(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    return plant::LoadError{path, "", "cannot open"};
  }
  Plan p;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (n == 1 && line != "# dp-capability plan 1") {
      return plant::LoadError{path, "line 1", "not a dp-capability plan"};
    }
    if (line.rfind("# study ", 0) == 0) {
      p.study_file = line.substr(8);
    }
    if (line.rfind("# hash ", 0) == 0) {
      p.hash = std::stoull(line.substr(7), nullptr, 16);
    }
    if (line.rfind("# cases ", 0) == 0) {
      for (std::string c : split(line.substr(8), ';')) {
        while (!c.empty() && c.front() == ' ') {
          c.erase(c.begin());
        }
        if (!c.empty()) {
          p.case_names.push_back(c);
        }
      }
    }
    if (line.empty() || line[0] == '#' || line[0] == 'i') {
      continue;
    }
    const auto v = split(line, ',');
    if (v.size() != 5) {
      return plant::LoadError{path, "line " + std::to_string(n), "expected 5 fields"};
    }
    try {
      p.jobs.push_back(
          Level3Job{std::stoul(v[0]), std::stoul(v[1]), std::stod(v[2]), std::stoull(v[3])});
      p.level1_numbers.push_back(std::stoi(v[4]));
    } catch (const std::exception&) {
      return plant::LoadError{path, "line " + std::to_string(n), "not a number"};
    }
  }
  return p;
}

bool run_shard(const StudyInputs& in, const Plan& plan, std::size_t k, std::size_t n,
               const std::string& dir, bool quiet, std::string& error) {
  auto l3 = Level3Analysis::create(in);
  if (!l3.ok()) {
    error = l3.error().message();
    return false;
  }
  std::vector<std::size_t> mine;
  for (std::size_t j = 0; j < plan.jobs.size(); ++j) {
    if (plan.jobs[j].id % n == k - 1) {
      mine.push_back(j);
    }
  }
  const std::string path =
      dir + "/level3_shard_" + std::to_string(k) + "_of_" + std::to_string(n) + ".csv";
  std::ofstream out(path);
  out << "# plan " << hex(plan.hash) << "\n" << kResultHeader << "\n";
  out.flush();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const std::size_t j = mine[i];
    Level3Result r;
    try {
      r = l3.value().run(plan.jobs[j], plan.level1_numbers[j]);
    } catch (const std::exception& e) {
      error = "job " + std::to_string(plan.jobs[j].id) + ": " + e.what();
      return false;
    }
    out << result_line(r) << "\n";
    out.flush();
    if (!quiet) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double left =
          el / static_cast<double>(i + 1) * static_cast<double>(mine.size() - i - 1);
      std::fprintf(stderr,
                   "dp-capability: shard %zu/%zu: %zu/%zu jobs done (%s, %g deg: DP %d), %.0f s, "
                   "about %.0f s left\n",
                   k, n, i + 1, mine.size(), in.cases[plan.jobs[j].case_index].name.c_str(),
                   plan.jobs[j].direction_deg, r.dp_number, el, left);
    }
  }
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

bool merge_shards(const StudyInputs& in, const Plan& plan, const std::string& dir,
                  std::string& error, CampaignTotals* totals) {
  std::map<std::size_t, std::string> by_id;  // id -> the line without its wall time
  std::map<std::size_t, std::vector<std::string>> fields;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("level3_shard_", 0) == 0 && e.path().extension() == ".csv") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    error = dir + ": no level3_shard_*.csv";
    return false;
  }
  for (const std::string& f : files) {
    std::ifstream s(f);
    std::string line;
    std::getline(s, line);
    if (line != "# plan " + hex(plan.hash)) {
      error = f;
      error.append(": of another plan (").append(line).append(", this plan ");
      error.append(hex(plan.hash)).append(")");
      return false;
    }
    std::getline(s, line);  // header
    while (std::getline(s, line)) {
      if (line.empty()) {
        continue;
      }
      auto v = split(line, ',');
      if (v.size() != 15) {
        error = f + ": a line with " + std::to_string(v.size()) + " fields (expected 15)";
        return false;
      }
      const std::size_t id = std::stoul(v[0]);
      if (id >= plan.jobs.size()) {
        error = f + ": job " + v[0] + " is not in the plan";
        return false;
      }
      const std::string key = line.substr(0, line.rfind(','));
      const auto it = by_id.find(id);
      if (it != by_id.end() && it->second != key) {
        error = f + ": job " + v[0] + " disagrees with an earlier result of it";
        return false;
      }
      by_id[id] = key;
      fields[id] = v;
    }
  }
  std::string missing;
  for (const Level3Job& j : plan.jobs) {
    if (by_id.count(j.id) == 0U) {
      missing += (missing.empty() ? "" : " ") + std::to_string(j.id);
    }
  }
  if (!missing.empty()) {
    error = "jobs without a result: " + missing;
    return false;
  }
  if (totals != nullptr) {
    *totals = {};
    for (const Level3Job& j : plan.jobs) {
      const auto& v = fields[j.id];
      ++totals->jobs;
      totals->runs += std::stoul(v[11]);
      totals->simulated_s += std::stod(v[12]);
      totals->job_wall_s += std::stod(v[14]);
    }
  }
  std::ofstream index(dir + "/level3_cases.csv");
  index << "case,file,group,removed\n";
  std::ostringstream md;
  md << "# DP capability, Level 3 (time domain, firmware cycle in the loop): " << in.vessel_name
     << "\n\nPlan " << hex(plan.hash) << ", " << plan.jobs.size() << " jobs. Criteria after "
     << in.study.level3.settle_s << " s of a " << in.study.level3.duration_s
     << " s run: low-frequency position error <= " << in.study.level3.footprint_radius_m
     << " m, heading error <= " << in.study.level3.heading_band_deg
     << " deg, failure cases tripped at " << in.study.level3.failure_time_s
     << " s with a transient <= " << in.study.level3.transient_excursion_m
     << " m, DP kept throughout. Per direction the lowest number over the seeds. A failure "
        "case's number is at most intact's at the same direction and seed (the failure run is "
        "the intact run until the trip; after it the looser transient bound applies, which "
        "alone could let a failure case hold more than intact): the own number and whether "
        "intact capped it are in its CSV.\n\n"
     << "| case | lowest Level 3 (direction) | lowest Level 1 | directions above Level 1 | "
        "directions capped by intact | runs | simulated h |\n|---|---|---|---|---|---|---|\n";
  // The intact case's own number per (direction, seed), when intact is planned.
  std::map<std::pair<double, std::uint64_t>, int> intact_number;
  for (const Level3Job& j : plan.jobs) {
    if (in.cases[j.case_index].thruster_ids.empty()) {
      intact_number[{j.direction_deg, j.seed}] = std::stoi(fields[j.id][5]);
    }
  }
  const bool capped_possible = !intact_number.empty();
  for (std::size_t c = 0; c < in.cases.size(); ++c) {
    if (std::none_of(plan.jobs.begin(), plan.jobs.end(),
                     [c](const Level3Job& j) { return j.case_index == c; })) {
      continue;  // not planned (dp-capability plan --case)
    }
    const std::string file = "level3_" + case_slug(in.cases[c].name) + ".csv";
    std::string removed;
    for (const auto& id : in.cases[c].thruster_ids) {
      removed.append(removed.empty() ? "" : " ").append(id);
    }
    index << in.cases[c].name << "," << file << "," << (in.cases[c].group ? 1 : 0) << "," << removed
          << "\n";
    std::ofstream csv(std::filesystem::path(dir) / file);
    csv << "direction_deg,dp_number,own_dp_number,capped_by_intact,level1_number,above_level1,"
           "footprint_m,heading_deg,transient_m,peak_utilisation,seeds\n";
    const bool failure = !in.cases[c].thruster_ids.empty();
    int lo3 = 99, lo1 = 99, above = 0, capped_dirs = 0;
    double lo_dir = 0.0, sim = 0.0;
    long runs = 0;
    for (const double d : in.study.directions_deg) {
      int worst = 99, worst_own = 99;
      const std::vector<std::string>* w = nullptr;
      int seeds = 0;
      for (const Level3Job& j : plan.jobs) {
        if (j.case_index != c || j.direction_deg != d) {
          continue;
        }
        const auto& v = fields[j.id];
        ++seeds;
        runs += std::stol(v[11]);
        sim += std::stod(v[12]);
        const int own = std::stoi(v[5]);
        int number = own;
        const auto it = intact_number.find({d, j.seed});
        if (failure && it != intact_number.end()) {
          number = std::min(own, it->second);
        }
        if (number < worst || (number == worst && own < worst_own)) {
          worst = number;
          worst_own = own;
          w = &v;
        }
      }
      if (w == nullptr) {
        continue;
      }
      const auto& v = *w;
      const bool capped = worst < worst_own;
      capped_dirs += capped ? 1 : 0;
      csv << d << "," << worst << "," << worst_own << "," << (capped ? 1 : 0) << "," << v[4] << ","
          << v[6] << "," << v[7] << "," << v[8] << "," << v[9] << "," << v[10] << "," << seeds
          << "\n";
      if (worst < lo3) {
        lo3 = worst;
        lo_dir = d;
      }
      lo1 = std::min(lo1, std::stoi(v[4]));
      above += std::stoi(v[6]);
    }
    md << "| " << in.cases[c].name << " | " << lo3 << " (" << lo_dir << " deg) | " << lo1 << " | "
       << above << " | "
       << (failure ? (capped_possible ? std::to_string(capped_dirs) : "intact not planned") : "-")
       << " | " << runs << " | " << sim / 3600.0 << " |\n";
  }
  md << "\nLevel 3 never searched above Level 1 + 1; a direction above Level 1 would be a dynamic "
        "capability above the static one and needs an explanation.\n";
  std::ofstream summary(dir + "/level3_summary.md");
  summary << md.str();
  if (!index || !summary) {
    error = dir + ": write failed";
    return false;
  }
  return true;
}

}  // namespace dp::capability
