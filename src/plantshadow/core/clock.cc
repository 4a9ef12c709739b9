#include "plantshadow/core/clock.h"

#include <chrono>
#include <thread>

namespace plantshadow {
namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

WallClock::WallClock() : origin_(SteadySeconds()) {}

double WallClock::Now() const { return SteadySeconds() - origin_; }

void WallClock::SleepFor(double seconds) {
  if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

void VirtualClock::SleepFor(double seconds) {
  if (seconds > 0) AdvanceTo(Now() + seconds);
}

void VirtualClock::AdvanceTo(double t) {
  double cur = now_.load();
  while (t > cur && !now_.compare_exchange_weak(cur, t)) {
  }
}

}  // namespace plantshadow
