#include "core/progress.hpp"

#include <algorithm>
#include <cstdio>

namespace pstac {

namespace {
std::string clock_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}
} // namespace

Progress::Progress(bool enabled, double end_time, double interval_s)
    : enabled_(enabled), end_time_(end_time), interval_(interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Progress::due() const {
  return enabled_ &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >=
             interval_;
}

void Progress::update(long step, double time, const std::string& extra, double work_done,
                      double work_ahead) {
  if (!due()) return;
  print(step, time, extra, false, work_done, work_ahead);
}

void Progress::finish(long step, double time, const std::string& extra) {
  if (enabled_) print(step, time, extra, true, -1.0, -1.0);
}

void Progress::print(long step, double time, const std::string& extra, bool final, double work_done,
                     double work_ahead) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  const double rate = since > 0 ? (step - last_step_) / since : 0.0;
  const double wall = elapsed();
  std::string eta = "-";
  if (!final && work_ahead >= 0.0 && work_done > last_work_ && since > 0.0)
    eta = clock_text(work_ahead * since / (work_done - last_work_));
  else if (!final && time > 0 && end_time_ > time)
    eta = clock_text(wall * (end_time_ - time) / time);
  // A run that goes on past its planned end (a scenario's later phase) stays at 100 %.
  const double percent = end_time_ > 0 ? std::min(100.0, 100.0 * time / end_time_) : 0.0;
  std::printf("%s step %9ld  t = %.4e s (%5.1f%%)  %9.1f steps/s  wall %s  ETA %s%s%s\n",
              final ? "done" : "    ", step, time, percent,
              final ? step / std::max(wall, 1e-9) : rate, clock_text(wall).c_str(), eta.c_str(),
              extra.empty() ? "" : "  ", extra.c_str());
  std::fflush(stdout);
  last_ = now;
  last_step_ = step;
  if (work_done >= 0.0) last_work_ = work_done;
}

} // namespace pstac
