// Trial-by-trial CSV log of a study (rank 0 writes; a line is flushed as soon as it is known).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace pstac::studies {

class TrialLog {
public:
  // Opens `path` (replacing an old file) on rank 0 and writes the header line; other ranks
  // hold a closed log and write nothing.
  TrialLog(const std::filesystem::path& path, const std::vector<std::string>& header, bool root);
  ~TrialLog();
  TrialLog(const TrialLog&) = delete;
  TrialLog& operator=(const TrialLog&) = delete;
  // One row: fields already formatted; commas inside a field are not allowed.
  void row(const std::vector<std::string>& fields);

private:
  std::FILE* file_ = nullptr;
  std::size_t columns_ = 0;
};

} // namespace pstac::studies
