#include "studies/trial_log.hpp"

#include "core/error.hpp"

namespace pstac::studies {

TrialLog::TrialLog(const std::filesystem::path& path, const std::vector<std::string>& header,
                   bool root)
    : columns_(header.size()) {
  if (!root) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw RunError(path.string() + ": cannot write the trial log");
  row(header);
}

TrialLog::~TrialLog() {
  if (file_) std::fclose(file_);
}

void TrialLog::row(const std::vector<std::string>& fields) {
  if (!file_) return;
  if (fields.size() != columns_) throw RunError("trial log: row with the wrong number of fields");
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k].find(',') != std::string::npos) throw RunError("trial log: comma in a field");
    line += (k ? "," : "") + fields[k];
  }
  line += "\n";
  std::fputs(line.c_str(), file_);
  std::fflush(file_); // a study takes hours at full size: show every trial at once
}

} // namespace pstac::studies
