// Issue 19: an identified plant overlay (plant_overlay:=) is in force in the nodes and said so: the latched
// hw/configuration ends with the overlay's summary, and a Ja that is safe on the configured plant but not on the
// identified one (0.115 kg.m^2 with the PD at Da 0.44, Ka 1: safe from about 0.1005 configured, 0.129 identified)
// is refused, the old Ja kept, the refusal saying "judged on the identified plant".
#include "suite_fixture.h"

#include <dynamic_reconfigure/client.h>
#include <rosgraph_msgs/Log.h>
#include <std_msgs/String.h>

#include <string>

#include "active_yoke/ControllerReconfigureConfig.h"
#include "active_yoke/ControllerState.h"
#include "reconfigure_request.h"

using namespace active_yoke;
using namespace active_yoke::rostest;

TEST(IdentifyOverlay, TheIdentifiedPlantIsInForceAndSaidSo) {
  ros::NodeHandle nh;
  Recorder<ControllerState> ctl(nh, "/pilot/controller/state");
  Recorder<rosgraph_msgs::Log> log(nh, "/rosout");
  Recorder<std_msgs::String> configuration(nh, "/pilot/hw/configuration");
  LockstepGate gate(nh, [&] { return ctl.connected() && log.connected(); });
  dynamic_reconfigure::Client<ControllerReconfigureConfig> client("/pilot/controller");
  ASSERT_TRUE(ros::service::waitForService("/pilot/controller/set_parameters", ros::Duration(kStartTimeout)));
  ASSERT_TRUE(waitCycle(ctl, 500, simBudget(0.5)));
  ASSERT_TRUE(waitUntil([&] { return configuration.size() > 0; }, 30.0));
  const std::string conf = configuration.last()->data;
  EXPECT_NE(conf.find("# plant overlay "), std::string::npos) << conf;
  EXPECT_NE(conf.find("identify_overlay_plant.yaml: k 650 (configured 800), f 3.1 (configured 2.5), Jm 0.19 "
                      "(configured 0.16), Jy 0.036 (configured 0.03), motor_kt 0.104 (configured 0.1)"),
            std::string::npos)
      << conf;

  const std::size_t mark = log.size();
  ControllerReconfigureConfig reply = request(0.115, 0.44, 1.0, 0.2);
  ASSERT_TRUE(client.setConfiguration(reply));
  EXPECT_DOUBLE_EQ(reply.Ja, 1.0) << "0.115 is below the smallest safe Ja on the identified plant: refused";
  std::string text;
  ASSERT_TRUE(waitUntil([&] {
    const auto msgs = log.snapshot();
    for (std::size_t i = mark; i < msgs.size(); ++i) {
      if (msgs[i]->msg.find("refused") != std::string::npos && msgs[i]->level >= rosgraph_msgs::Log::ERROR) {
        text = msgs[i]->msg;
        return true;
      }
    }
    return false;
  }, 30.0)) << "no refusal on /rosout";
  EXPECT_NE(text.find("[judged on the identified plant of "), std::string::npos) << text;
  EXPECT_NE(text.find("identify_overlay_plant.yaml]"), std::string::npos) << text;
  const std::uint64_t k = ctl.last()->cycle;
  ASSERT_TRUE(waitCycle(ctl, k + 300, simBudget(0.3)));
  EXPECT_DOUBLE_EQ(ctl.last()->Ja, 1.0);
}

ACTIVE_YOKE_ROSTEST_MAIN("identify_overlay_test")
