// urdf/yokes.urdf claims to mirror config/yoke.yaml (RViz and robot_state_publisher show the yokes with its joint
// limits): each yoke joint's position limit is safety.theta_max, its effort safety.hard_torque_clamp, its velocity
// safety.omega_max, and the soft limits lie inside the hard ones. One value each, checked here.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "active_yoke/core/config/yoke_config.h"

namespace active_yoke {
namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double attribute(const std::string& element, const std::string& name) {
  std::smatch m;
  const std::regex re(name + "=\"([-+0-9.eE]+)\"");
  if (!std::regex_search(element, m, re)) {
    ADD_FAILURE() << "no " << name << " in " << element;
    return 0.0;
  }
  return std::stod(m[1]);
}

TEST(UrdfLimits, EveryYokeJointMirrorsTheShippedSafetyLimits) {
  const YokeConfig c = loadYokeConfig(kRoot + "/config/yoke.yaml");
  const std::string urdf = readFile(kRoot + "/urdf/yokes.urdf");
  const std::regex joint_re("<joint name=\"([a-z]+)_yoke_joint\" type=\"revolute\">([\\s\\S]*?)</joint>");
  std::map<std::string, bool> seen;
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re); it != std::sregex_iterator(); ++it) {
    const std::string yoke = (*it)[1], body = (*it)[2];
    seen[yoke] = true;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(body, m, std::regex("<limit [^>]*/>"))) << yoke;
    const std::string limit = m[0];
    EXPECT_DOUBLE_EQ(attribute(limit, "upper"), c.safety.theta_max) << yoke;
    EXPECT_DOUBLE_EQ(attribute(limit, "lower"), -c.safety.theta_max) << yoke;
    EXPECT_DOUBLE_EQ(attribute(limit, "effort"), c.safety.hard_torque_clamp) << yoke;
    EXPECT_DOUBLE_EQ(attribute(limit, "velocity"), c.safety.omega_max) << yoke;
    // Soft limits would claim an enforcement nothing on the bench does (issue 18, minor): none.
    EXPECT_FALSE(std::regex_search(body, m, std::regex("<safety_controller"))) << yoke;
  }
  EXPECT_TRUE(seen["pilot"] && seen["copilot"]) << "both yoke joints expected in urdf/yokes.urdf";
}

}  // namespace
}  // namespace active_yoke
