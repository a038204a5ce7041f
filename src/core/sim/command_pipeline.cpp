#include "active_yoke/core/sim/command_pipeline.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace active_yoke {

CommandPipeline::CommandPipeline(int delay_samples) {
  if (delay_samples < 0)
    throw std::invalid_argument("command_delay = " + std::to_string(delay_samples) + ": must be an integer >= 0 [samples]");
  slots_.assign(static_cast<std::size_t>(delay_samples), 0.0);
}

double CommandPipeline::push(double torque) {
  if (slots_.empty()) {
    last_ = torque;
    return torque;
  }
  const double now = slots_[head_];
  slots_[head_] = torque;
  head_ = (head_ + 1) % slots_.size();
  return now;
}

double CommandPipeline::next() const { return slots_.empty() ? last_ : slots_[head_]; }

void CommandPipeline::clear() {
  std::fill(slots_.begin(), slots_.end(), 0.0);
  last_ = 0.0;
}

}  // namespace active_yoke
