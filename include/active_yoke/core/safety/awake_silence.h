// How long a listener has been awake and heard nothing from a speaker: the lockstep monitor's wall-clock half of
// "the hardware is stale". The wall time between two of the listener's own ticks counts at most `max_tick`, so a
// listener that was itself stopped (SIGSTOP) or starved does not count its own absence as the speaker's silence:
// the speaker's messages of that time wait unread in the listener's socket, and may be read only after the
// listener's first check once it runs again. Allocation-free; times are any monotonic clock in seconds.
#pragma once

namespace active_yoke {

class AwakeSilence {
 public:
  // max_tick [s] > 0: the most one gap between ticks (or a tick and the last message) adds.
  explicit AwakeSilence(double max_tick);

  void heard(double now);  // a message came: the silence starts again
  void tick(double now);   // the listener is awake: the time since its last tick counts, up to max_tick
  double silence() const { return silence_; }  // [s] awake without a message since the last heard()
  bool heardAny() const { return heard_any_; }

 private:
  double max_tick_;
  double last_ = 0.0;
  double silence_ = 0.0;
  bool started_ = false;
  bool heard_any_ = false;
};

}  // namespace active_yoke
