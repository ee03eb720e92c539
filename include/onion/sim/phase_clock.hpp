#pragma once
#include <chrono>

// Wall seconds by part of the step loop: enter(part) books the time since the last enter() to
// the part it named, and the clock's end books the last. So a step reads as its phases in
// order, each opened by one line.
namespace onion::sim {

class PhaseClock {
 public:
  explicit PhaseClock(double& first) : part_(&first), since_(Clock::now()) {}
  ~PhaseClock() { book(); }
  PhaseClock(const PhaseClock&) = delete;
  PhaseClock& operator=(const PhaseClock&) = delete;

  void enter(double& part) {
    book();
    part_ = &part;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void book() {
    const Clock::time_point now = Clock::now();
    *part_ += std::chrono::duration<double>(now - since_).count();
    since_ = now;
  }

  double* part_;
  Clock::time_point since_;
};

}  // namespace onion::sim
