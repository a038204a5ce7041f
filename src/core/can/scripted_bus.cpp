#include "active_yoke/core/can/scripted_bus.h"

#include <stdexcept>

#include "active_yoke/core/can/candump.h"

namespace active_yoke {
namespace can {

ScriptedBus::ScriptedBus(const std::vector<std::string>& script) {
  for (std::size_t i = 0; i < script.size(); ++i) {
    const std::string& line = script[i];
    const std::size_t p = line.find_first_not_of(' ');
    if (p == std::string::npos || (line[p] != '>' && line[p] != '<')) {
      throw std::invalid_argument("script step " + std::to_string(i) + " = '" + line +
                                  "': must start with '>' (expected TX) or '<' (injected RX)");
    }
    const std::size_t f = line.find_first_not_of(' ', p + 1);
    const std::string frame_text = f == std::string::npos ? "" : line.substr(f);
    CanFrame frame;
    std::string error;
    if (!parseCandumpFrame(frame_text, frame, &error)) {
      throw std::invalid_argument("script step " + std::to_string(i) + ": " + error);
    }
    steps_.push_back(Step{line[p] == '>', frame, frame_text});
  }
}

bool ScriptedBus::send(const CanFrame& frame) {
  sent_.push_back(frame);
  if (next_ == steps_.size()) {
    failures_.push_back("unexpected TX " + toCandump(frame) + " after the end of the script");
    return false;
  }
  const Step& s = steps_[next_];
  if (!s.expect_tx) {
    failures_.push_back("unexpected TX " + toCandump(frame) + " at step " + std::to_string(next_) +
                        " while the script waits to inject " + s.text);
    return false;
  }
  if (!sameFrame(s.frame, frame)) {
    failures_.push_back("step " + std::to_string(next_) + ": expected TX " + toCandump(s.frame) + ", got " +
                        toCandump(frame));
    return false;
  }
  ++next_;
  return true;
}

bool ScriptedBus::receive(CanFrame& frame) {
  if (next_ == steps_.size() || steps_[next_].expect_tx) return false;
  frame = steps_[next_].frame;
  ++next_;
  return true;
}

std::string ScriptedBus::report() const {
  std::string r;
  for (const std::string& f : failures_) r += f + "\n";
  if (!done()) {
    r += "script stopped at step " + std::to_string(next_) + ": " + (steps_[next_].expect_tx ? "> " : "< ") +
         steps_[next_].text + "\n";
  }
  return r;
}

}  // namespace can
}  // namespace active_yoke
