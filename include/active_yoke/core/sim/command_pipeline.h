// A drive's command delay: the torque sent at cycle k acts d cycles later. Kept outside YokePlantSim so that a
// disable empties it, as a real drive's disable drops the torque it had queued. Fixed size, allocation-free
// after construction.
#pragma once

#include <cstddef>
#include <vector>

namespace active_yoke {

class CommandPipeline {
 public:
  explicit CommandPipeline(int delay_samples);  // >= 0; throws std::invalid_argument otherwise

  // Queues `torque` and returns the torque that acts now (sent `delay` cycles ago; with delay 0, `torque`).
  double push(double torque);
  // The torque that will act over the coming period if nothing else happens: the oldest queued one.
  double next() const;
  void clear();
  int delay() const { return static_cast<int>(slots_.size()); }

 private:
  std::vector<double> slots_;
  std::size_t head_ = 0;
  double last_ = 0.0;  // delay 0: the latest pushed torque
};

}  // namespace active_yoke
