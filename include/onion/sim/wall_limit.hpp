#pragma once
#include <chrono>
#include <string>
#include <string_view>

// `onion run --wall-limit T`: a run in a batch job stops cleanly, with a checkpoint, before the
// job's time runs out, as Athena++'s `-t` does, so that the next job continues it with
// `onion run --restart DIR`.
namespace onion::sim {

// Seconds in a time limit written as Slurm writes one (sbatch --time): "minutes",
// "minutes:seconds", "hours:minutes:seconds", "days-hours", "days-hours:minutes" or
// "days-hours:minutes:seconds", with minutes and seconds below 60 and hours below 24 after
// the first field. Throws InputError naming `option` and the text for anything else or a
// limit of zero.
[[nodiscard]] double parse_wall_limit(std::string_view text, std::string_view option);

// When a run must stop to be done before its limit: after the first step at which what is
// left would not cover a reserve for the last step, its checkpoint and the end of its output,
// each measured as the run goes: twice the longest step so far (with its outputs), twice the
// longest checkpoint, 2 ms per snapshot (the copy of each into the finished run.h5 costs up
// to 1.7 ms, docs/benchmarks.md) and one second.
class WallLimit {
 public:
  using Clock = std::chrono::steady_clock;

  WallLimit() = default;  // no limit
  // `seconds` from `start` (the program's start: a job's clock runs from there); `text` as
  // the user wrote it, for the run's last line.
  WallLimit(double seconds, Clock::time_point start, std::string text);

  [[nodiscard]] bool set() const { return seconds_ > 0.0; }
  [[nodiscard]] const std::string& text() const { return text_; }

  void step_took(double seconds);
  void checkpoint_took(double seconds);
  // Whether the run stops now, with `snapshots` written so far.
  [[nodiscard]] bool reached(Clock::time_point now, long snapshots) const;
  // The reserve that reached() keeps, in seconds.
  [[nodiscard]] double reserve(long snapshots) const;

 private:
  double seconds_ = 0.0;
  Clock::time_point start_{};
  std::string text_;
  double longest_step_ = 0.0, longest_checkpoint_ = 0.0;
};

}  // namespace onion::sim
