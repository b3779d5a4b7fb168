// Runs many independent scenario runs of a study over groups of MPI ranks, with a cache
// and a resumable log (runs.tsv) so that a restarted study repeats no finished run.
#pragma once

#include "scenarios/registry.hpp"

#include <filesystem>
#include <map>
#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::studies {

struct FarmJob {
  std::string config;                 // scenario config file
  std::string scenario;               // the scenario that file names (sets the output order)
  std::vector<std::string> overrides; // "section.key=value", applied in order
};

struct FarmResult {
  bool ok = false;
  scenarios::Outputs outputs; // every output of the scenario (NaN where undefined)
  double wall_seconds = 0.0;  // of the run (for a result from the log: of the logged run)
  bool ran = false;           // run (now or in the log); false: never run
};

class RunFarm {
public:
  // Collective over `comm`. The ranks are split into groups of `ranks_per_run` (the last
  // group may be smaller); each group runs one job at a time on its own communicator.
  // `dir`: run directories go to dir/runs/NNNNNN for scenarios that write them (unless the
  // job's overrides set output.dir themselves), and the log
  // to dir/runs.tsv; with `resume`, finished runs found in that log are not run again. A run
  // is known by its config's path and content (every value, included files too), its
  // overrides and the pstac build (git describe at configure time): editing a config or
  // configuring another version runs it anew.
  RunFarm(MPI_Comm comm, int ranks_per_run, std::filesystem::path dir, bool resume, bool quiet);
  ~RunFarm();
  RunFarm(const RunFarm&) = delete;
  RunFarm& operator=(const RunFarm&) = delete;

  // Runs the jobs (cached ones are not rerun) and returns every result on every rank.
  // A job whose run throws gets ok = false; its message is printed by the rank that saw it.
  std::vector<FarmResult> run(const std::vector<FarmJob>& jobs);

  // The logged result of each job, running nothing (ran = false where the log has none).
  std::vector<FarmResult> lookup(const std::vector<FarmJob>& jobs);

  long runs() const { return runs_; }             // simulations run by this farm
  long cache_hits() const { return cache_hits_; } // jobs answered from the cache or the log
  int groups() const { return groups_; }

private:
  std::string key_of(const FarmJob& job);
  const std::string& digest_of(const std::string& config);
  void append_log(const std::string& key, const FarmResult& r);

  MPI_Comm comm_;
  MPI_Comm group_comm_ = MPI_COMM_NULL;
  int rank_ = 0, group_ = 0, groups_ = 1, group_rank_ = 0;
  std::filesystem::path dir_;
  bool quiet_ = false;
  std::map<std::string, FarmResult> cache_;
  std::map<std::string, std::string> digests_; // config path -> digest of its content
  std::FILE* log_ = nullptr;
  long runs_ = 0, cache_hits_ = 0, next_dir_ = 0;
};

} // namespace pstac::studies
