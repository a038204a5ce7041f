// A scripted fake bus for protocol tests, in candump notation:
//   "> 601#4000100000000000"   the code under test must send exactly this frame next
//   "< 581#4300100092010600"   then this frame is delivered to it
// Steps run strictly in order. The code under test sends through this FrameSink; the test pumps received
// frames with receive() and feeds them to the code. Any deviation (wrong frame, frame sent while the
// script waits to inject, extra frame after the end) is recorded in failures() and the frame is refused.
#pragma once

#include <string>
#include <vector>

#include "active_yoke/core/can/can_frame.h"

namespace active_yoke {
namespace can {

class ScriptedBus : public FrameSink {
 public:
  // Throws std::invalid_argument naming the step and its text for a line that is not "> frame" / "< frame".
  explicit ScriptedBus(const std::vector<std::string>& script);

  bool send(const CanFrame& frame) override;
  // The next frame to inject, if the next step is an injection (the step is consumed).
  bool receive(CanFrame& frame);

  bool done() const { return next_ == steps_.size(); }
  std::size_t position() const { return next_; }
  const std::vector<std::string>& failures() const { return failures_; }
  const std::vector<CanFrame>& sent() const { return sent_; }  // everything the code sent, in order
  // All failures and, if the script is not finished, the first step still waiting; empty when all is well.
  std::string report() const;

 private:
  struct Step {
    bool expect_tx;
    CanFrame frame;
    std::string text;
  };
  std::vector<Step> steps_;
  std::size_t next_ = 0;
  std::vector<std::string> failures_;
  std::vector<CanFrame> sent_;
};

}  // namespace can
}  // namespace active_yoke
