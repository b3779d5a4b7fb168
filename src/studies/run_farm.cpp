#include "studies/run_farm.hpp"

#include "core/config/config.hpp"
#include "core/error.hpp"
#include "pstac/build_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <sstream>

namespace pstac::studies {

namespace {

// The outputs, then the run's wall time under a name no scenario output has.
constexpr const char* kWall = "@wall_time_s";

std::string encode(const scenarios::Outputs& o, double wall) {
  std::string s;
  for (const auto& [name, v] : o) s += fmt::format("{}{}={:.17g}", s.empty() ? "" : ";", name, v);
  return s + fmt::format("{}{}={:.6g}", s.empty() ? "" : ";", kWall, wall);
}

scenarios::Outputs decode(const std::string& s) {
  scenarios::Outputs o;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) continue;
    o[item.substr(0, eq)] = std::strtod(item.c_str() + eq + 1, nullptr);
  }
  return o;
}

void bcast_string(std::string& s, MPI_Comm comm) {
  long n = static_cast<long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, comm);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
}

} // namespace

RunFarm::RunFarm(MPI_Comm comm, int ranks_per_run, std::filesystem::path dir, bool resume,
                 bool quiet)
    : comm_(comm), dir_(std::move(dir)), quiet_(quiet) {
  int size = 1;
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size);
  const int k = std::max(1, std::min(ranks_per_run, size));
  group_ = rank_ / k;
  groups_ = (size + k - 1) / k;
  MPI_Comm_split(comm_, group_, rank_, &group_comm_);
  MPI_Comm_rank(group_comm_, &group_rank_);
  // The log of an earlier run of the same study: rank 0 reads it, every rank gets the cache.
  const std::filesystem::path log = dir_ / "runs.tsv";
  std::string text;
  if (rank_ == 0 && resume && std::filesystem::exists(log)) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  bcast_string(text, comm_);
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto t1 = line.find('\t');
    const auto t2 = t1 == std::string::npos ? t1 : line.find('\t', t1 + 1);
    if (t2 == std::string::npos || line.rfind("#", 0) == 0) continue;
    FarmResult r;
    r.ok = line.substr(t1 + 1, t2 - t1 - 1) == "ok";
    r.outputs = decode(line.substr(t2 + 1));
    if (auto w = r.outputs.find(kWall); w != r.outputs.end()) {
      r.wall_seconds = w->second;
      r.outputs.erase(w);
    }
    r.ran = true;
    if (r.ok) cache_[line.substr(0, t1)] = r; // failed runs are tried again
  }
  if (rank_ == 0) {
    std::filesystem::create_directories(dir_);
    log_ = std::fopen(log.c_str(), resume ? "a" : "w");
    if (!log_) throw RunError("cannot write " + log.string());
    if (!resume || text.empty())
      std::fprintf(log_, "# pstac study runs: config|overrides<TAB>status<TAB>outputs (SI)\n");
    std::fflush(log_);
  }
}

RunFarm::~RunFarm() {
  if (log_) std::fclose(log_);
  if (group_comm_ != MPI_COMM_NULL) MPI_Comm_free(&group_comm_);
}

// FNV-1a of the effective configuration (every key, included files and defaults resolved),
// read the same way on every rank; with the build's git describe.
const std::string& RunFarm::digest_of(const std::string& config) {
  auto it = digests_.find(config);
  if (it == digests_.end()) {
    const std::string text = config::load_local(config, {}, &scenarios::schema_of).effective_ini() +
                             pstac::build::git_describe;
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ULL;
    it = digests_.emplace(config, fmt::format("{:016x}", h)).first;
  }
  return it->second;
}

std::string RunFarm::key_of(const FarmJob& job) {
  std::string k = job.scenario + "|" + job.config + "@" + digest_of(job.config);
  for (const auto& o : job.overrides) k += "|" + o;
  return k;
}

void RunFarm::append_log(const std::string& key, const FarmResult& r) {
  if (!log_) return;
  std::fprintf(log_, "%s\t%s\t%s\n", key.c_str(), r.ok ? "ok" : "failed",
               encode(r.outputs, r.wall_seconds).c_str());
  std::fflush(log_);
}

std::vector<FarmResult> RunFarm::lookup(const std::vector<FarmJob>& jobs) {
  std::vector<FarmResult> out(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (auto it = cache_.find(key_of(jobs[i])); it != cache_.end()) out[i] = it->second;
  return out;
}

std::vector<FarmResult> RunFarm::run(const std::vector<FarmJob>& jobs) {
  std::vector<FarmResult> out(jobs.size());
  std::vector<std::size_t> todo;
  std::vector<std::string> keys(jobs.size());
  std::map<std::string, std::size_t> first_of; // duplicates inside one batch run once
  std::vector<std::size_t> duplicate_of(jobs.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    keys[i] = key_of(jobs[i]);
    if (auto it = cache_.find(keys[i]); it != cache_.end()) {
      out[i] = it->second;
      ++cache_hits_;
    } else if (auto f = first_of.find(keys[i]); f != first_of.end()) {
      duplicate_of[i] = f->second;
      ++cache_hits_;
    } else {
      first_of.emplace(keys[i], i);
      todo.push_back(i);
    }
  }
  // Every job's outputs travel as a fixed-width row: status, wall time, then the scenario's
  // outputs in
  // its declared order. Each group's rank 0 fills the rows of its jobs; a sum gathers them.
  auto info_of = [&](std::size_t i) -> const scenarios::ScenarioInfo& {
    const scenarios::ScenarioInfo* s = scenarios::find(jobs[i].scenario);
    if (!s || !s->measure)
      throw InputError("scenario '" + jobs[i].scenario + "' has no outputs a study can read");
    return *s;
  };
  constexpr std::size_t kFirst = 2; // status, wall time
  std::size_t width = kFirst;
  for (std::size_t i : todo) width = std::max(width, info_of(i).outputs.size() + kFirst);
  std::vector<double> buf(todo.size() * width, 0.0);
  std::vector<double> nan_flag(buf.size(), 0.0); // NaN does not survive a sum: sent apart
  for (std::size_t t = 0; t < todo.size(); ++t) {
    if (static_cast<int>(t % static_cast<std::size_t>(groups_)) != group_) continue;
    const FarmJob& job = jobs[todo[t]];
    const scenarios::ScenarioInfo& s = info_of(todo[t]);
    double* row = buf.data() + t * width;
    std::vector<std::string> ov = job.overrides;
    // Scenarios that write a run directory get their own under dir/runs.
    const bool own_dir = std::any_of(
        ov.begin(), ov.end(), [](const std::string& o) { return o.rfind("output.dir=", 0) == 0; });
    if (s.name != "impact" && !own_dir)
      ov.push_back("output.dir=" + (dir_ / "runs" / fmt::format("{:06d}", next_dir_ + t)).string());
    const double started = MPI_Wtime();
    try {
      const config::Config cfg = config::load(job.config, ov, &scenarios::schema_of, group_comm_);
      if (cfg.scenario() != s.name)
        throw InputError(job.config + " is scenario '" + cfg.scenario() + "', not '" + s.name +
                         "'");
      scenarios::RunContext ctx;
      ctx.comm = group_comm_;
      ctx.quiet = ctx.nested = true;
      const scenarios::Outputs o = s.measure(cfg, ctx);
      if (group_rank_ == 0) {
        row[0] = 1.0;
        row[1] = MPI_Wtime() - started;
        for (std::size_t k = 0; k < s.outputs.size(); ++k) {
          const auto it = o.find(s.outputs[k].name);
          const double v = it == o.end() ? std::nan("") : it->second;
          if (std::isnan(v))
            nan_flag[t * width + k + kFirst] = 1.0;
          else
            row[k + kFirst] = v;
        }
      }
    } catch (const std::exception& e) {
      if (group_rank_ == 0) {
        row[0] = -1.0;
        row[1] = MPI_Wtime() - started;
        std::fprintf(stderr, "pstac: study run failed (%s): %s\n", keys[todo[t]].c_str(), e.what());
      }
    }
  }
  next_dir_ += static_cast<long>(todo.size());
  if (!buf.empty()) {
    MPI_Allreduce(MPI_IN_PLACE, buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE, MPI_SUM,
                  comm_);
    MPI_Allreduce(MPI_IN_PLACE, nan_flag.data(), static_cast<int>(nan_flag.size()), MPI_DOUBLE,
                  MPI_SUM, comm_);
  }
  for (std::size_t t = 0; t < todo.size(); ++t) {
    const std::size_t i = todo[t];
    const scenarios::ScenarioInfo& s = info_of(i);
    const double* row = buf.data() + t * width;
    FarmResult r;
    r.ok = row[0] > 0.0;
    r.ran = true;
    r.wall_seconds = row[1];
    if (r.ok)
      for (std::size_t k = 0; k < s.outputs.size(); ++k)
        r.outputs[s.outputs[k].name] =
            nan_flag[t * width + k + kFirst] > 0.0 ? std::nan("") : row[k + kFirst];
    out[i] = r;
    if (r.ok) cache_[keys[i]] = r;
    if (rank_ == 0) append_log(keys[i], r);
    ++runs_;
  }
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (duplicate_of[i] < jobs.size()) out[i] = out[duplicate_of[i]];
  return out;
}

} // namespace pstac::studies
