// Safe live impedance through a real dynamic_reconfigure::Client:
//  - Ja = 0.1 (felt: the shipped config compensates the yoke) with the PD is below the smallest safe felt Ja of
//    the pilot envelope (about 0.1005), and the refusal says "(felt)": the
//    reply holds the old Ja = 1.0, the controller keeps it, and the refusal in the controller's log (/rosout)
//    names "the smallest safe Ja = L kg.m^2" with 0.1 < L < 1.0 (1.0 is the accepted default start-up);
//  - Ja = L, the named limit, is accepted and reaches the loop; a Ja just below it (0.97 L) is refused again.
#include "suite_fixture.h"

#include <dynamic_reconfigure/client.h>
#include <rosgraph_msgs/Log.h>

#include <cstdlib>
#include <string>

#include "active_yoke/ControllerReconfigureConfig.h"
#include "reconfigure_request.h"
#include "active_yoke/ControllerState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

namespace {

const char kLimitText[] = "smallest safe Ja = ";


// The named limit of the newest refusal logged after `since` messages, or a negative value when none.
double namedLimit(const Recorder<rosgraph_msgs::Log>& log, std::size_t since, std::string* text = nullptr) {
  const auto msgs = log.snapshot();
  for (std::size_t i = msgs.size(); i-- > since;) {
    const std::string& m = msgs[i]->msg;
    const auto at = m.find(kLimitText);
    if (msgs[i]->level < rosgraph_msgs::Log::ERROR || at == std::string::npos) continue;
    if (text) *text = m;
    return std::strtod(m.c_str() + at + sizeof(kLimitText) - 1, nullptr);
  }
  return -1.0;
}

}  // namespace

TEST(SafeImpedance, UnsafeJaRefusedWithTheLimitNamedSafeJaAccepted) {
  ros::NodeHandle nh;
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  Recorder<rosgraph_msgs::Log> log(nh, "/rosout");
  LockstepGate gate(nh, [&] { return ctl.connected() && log.connected(); });
  dynamic_reconfigure::Client<ControllerReconfigureConfig> client("/pilot/controller");
  ASSERT_TRUE(ros::service::waitForService("/pilot/controller/set_parameters", ros::Duration(kStartTimeout)));
  ASSERT_TRUE(waitCycle(ctl, 1000, simBudget(1.0)));
  ASSERT_DOUBLE_EQ(ctl.last()->Ja, 1.0) << "the default start-up Ja (config/yoke.yaml) was expected";

  // Below the limit: refused, old values kept, the limit named.
  std::size_t log_mark = log.size();
  ControllerReconfigureConfig reply = request(0.1, 0.44, 1.0, 0.2);
  ASSERT_TRUE(client.setConfiguration(reply));
  EXPECT_DOUBLE_EQ(reply.Ja, 1.0);
  EXPECT_DOUBLE_EQ(reply.Da, 0.44);
  EXPECT_DOUBLE_EQ(reply.Ka, 1.0);
  double limit = -1.0;
  std::string text;
  ASSERT_TRUE(waitUntil([&] { return (limit = namedLimit(log, log_mark, &text)) > 0.0; }, 30.0))
      << "no refusal naming the smallest safe Ja on /rosout";
  EXPECT_GT(limit, 0.1) << text;
  EXPECT_LT(limit, 1.0) << text;
  EXPECT_NE(text.find("Ja = 0.1 kg.m^2"), std::string::npos) << text;
  EXPECT_NE(text.find("Da = 0.44 N.m.s/rad, Ka = 1 N.m/rad"), std::string::npos) << text;
  EXPECT_NE(text.find("safety factor"), std::string::npos) << text;
  // The shipped config compensates the yoke: the refusal says the Ja it speaks of is the felt one.
  EXPECT_NE(text.find("Ja = 0.1 kg.m^2 (felt)"), std::string::npos) << text;

  const std::uint64_t k_refused = ctl.last()->cycle;
  ASSERT_TRUE(waitCycle(ctl, k_refused + 500, simBudget(0.5)));
  for (const auto& s : ctl.snapshot()) {
    if (s->cycle >= k_refused) {
      ASSERT_DOUBLE_EQ(s->Ja, 1.0) << "cycle " << s->cycle;
    }
  }

  // The named limit itself: accepted, and the loop moves to it.
  reply = request(limit, 0.44, 1.0, 0.2);
  ASSERT_TRUE(client.setConfiguration(reply));
  EXPECT_DOUBLE_EQ(reply.Ja, limit);
  const std::uint64_t k_accepted = ctl.last()->cycle;
  ASSERT_TRUE(waitCycle(ctl, k_accepted + 1500, simBudget(1.5)));
  EXPECT_NEAR(ctl.last()->Ja, limit, 0.01 * limit) << "after 7 smoothing time constants";

  // Just below it: refused again, the accepted limit stays.
  log_mark = log.size();
  reply = request(0.97 * limit, 0.44, 1.0, 0.2);
  ASSERT_TRUE(client.setConfiguration(reply));
  EXPECT_DOUBLE_EQ(reply.Ja, limit);
  ASSERT_TRUE(waitUntil([&] { return namedLimit(log, log_mark) > 0.0; }, 30.0));
  EXPECT_DOUBLE_EQ(namedLimit(log, log_mark), limit) << "the same (Da, Ka) must name the same limit";
}

ACTIVE_YOKE_ROSTEST_MAIN("safe_impedance_test")
