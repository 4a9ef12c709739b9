// Clocks: the wall clock for real cameras, and a virtual clock that the virtual
// camera advances with every move, settle and frame, so a capture on it reports
// camera seconds while the computer works as fast as it can.
//
// Contract: Now() is monotonic seconds since an arbitrary origin. SleepFor() on
// the virtual clock only advances it; it never sleeps on the wall clock.
#pragma once

#include <atomic>
#include <memory>

namespace plantshadow {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double Now() const = 0;
  virtual void SleepFor(double seconds) = 0;
  virtual bool IsVirtual() const = 0;
};

class WallClock final : public Clock {
 public:
  WallClock();
  double Now() const override;
  void SleepFor(double seconds) override;
  bool IsVirtual() const override { return false; }

 private:
  double origin_;
};

class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(double start_seconds = 0.0) : now_(start_seconds) {}
  double Now() const override { return now_.load(); }
  void SleepFor(double seconds) override;
  bool IsVirtual() const override { return true; }
  // Moves the clock to `t` if it is later than now (never backwards).
  void AdvanceTo(double t);

 private:
  std::atomic<double> now_;
};

}  // namespace plantshadow
