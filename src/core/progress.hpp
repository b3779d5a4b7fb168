// Progress lines on rank 0: step, simulated time, steps/s and ETA at a wall-clock interval.
#pragma once

#include <chrono>
#include <string>

namespace pstac {

class Progress {
public:
  // `enabled` is false on ranks other than 0 and with --quiet.
  Progress(bool enabled, double end_time, double interval_s);
  // Whether the next update() prints a line (the interval has passed).
  bool due() const;
  // Prints a line when the interval has passed; `extra` is appended (e.g. particle count).
  // Given the work done so far and the work still ahead (any unit, e.g. particle-steps), the
  // ETA is the work ahead at the rate of the last interval; otherwise it assumes that every
  // simulated second costs what the ones so far cost, which is wrong while a pour still adds
  // particles (3x too short for the quickstart).
  void update(long step, double time, const std::string& extra = {}, double work_done = -1.0,
              double work_ahead = -1.0);
  void finish(long step, double time, const std::string& extra = {});
  double elapsed() const; // wall seconds since construction

private:
  void print(long step, double time, const std::string& extra, bool final, double work_done,
             double work_ahead);
  bool enabled_;
  double end_time_, interval_;
  std::chrono::steady_clock::time_point start_, last_;
  long last_step_ = 0;
  double last_work_ = 0.0;
};

} // namespace pstac
