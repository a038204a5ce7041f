// Issue 19: identify.launch through the suite, in lockstep. The launch runs by itself (hardware node, monitor,
// identify node, sim backend or the virtual CAN bench); this test watches it and judges what it wrote:
//   ~expect identified: OUTPUT/plant.yaml's plant against the simulated truth (~truth_file: k, Jm, Jy within
//     3 %, f within 10 %, motor_kt within 2 %, Coulomb friction within 0.03 N.m, every 95 % interval holding the
//     truth), its verdict containing ~verdict_contains; the session bag exists.
//   ~expect stopped: the identify node's status and OUTPUT/report.txt name ~reason, no plant.yaml is written,
//     no torque was applied from the cycle the hardware flagged the stop's cause (or at all: ~max_torque).
#include "suite_fixture.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/YokeState.h"

using namespace active_yoke;
using namespace active_yoke::rostest;
namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool starts(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST(IdentifyLaunch, Outcome) {
  ros::NodeHandle nh, pnh("~");
  std::string output, expect, truth_file, reason, verdict_contains;
  ASSERT_TRUE(pnh.getParam("output", output));
  ASSERT_TRUE(pnh.getParam("expect", expect));
  pnh.param<std::string>("truth_file", truth_file, "");
  pnh.param<std::string>("reason", reason, "");
  pnh.param<std::string>("verdict_contains", verdict_contains, "");
  std::string check_keys;  // space-separated: only these keys of the truth are judged ("" = all)
  pnh.param<std::string>("check_keys", check_keys, "");
  bool check_offset = true;
  pnh.param("check_offset", check_offset, true);
  double max_torque = -1.0, timeout = 300.0;
  pnh.param("max_torque", max_torque, -1.0);
  pnh.param("timeout", timeout, 300.0);

  Recorder<YokeState> hw(nh, "/pilot/hw/state");
  Recorder<std_msgs::String> status(nh, "/pilot/identify/status");
  const auto t0 = ros::WallTime::now();
  std::string last;
  ASSERT_TRUE(waitUntil([&] {
    const auto m = status.last();
    if (!m) return false;
    last = m->data;
    return starts(last, "done:") || starts(last, "stopped:") || starts(last, "failed:");
  }, timeout)) << "identify did not end within " << timeout << " s (wall); last status '" << last << "'";
  std::printf("identify ended after %.1f s (wall): %s\n", (ros::WallTime::now() - t0).toSec(), last.c_str());
  const std::string plant_yaml = output + "/plant.yaml";

  if (expect == "stopped") {
    EXPECT_TRUE(starts(last, "stopped:")) << last;
    EXPECT_NE(last.find(reason), std::string::npos) << "status '" << last << "' does not name '" << reason << "'";
    ASSERT_TRUE(waitUntil([&] { return fs::exists(output + "/report.txt"); }, 10.0));
    ros::WallDuration(0.2).sleep();
    const std::string report = readText(output + "/report.txt");
    EXPECT_NE(report.find("STOPPED"), std::string::npos) << report;
    EXPECT_NE(report.find(reason), std::string::npos) << report;
    EXPECT_FALSE(fs::exists(plant_yaml)) << "a stopped identification wrote " << plant_yaml;
    const auto states = hw.snapshot();
    ASSERT_FALSE(states.empty());
    // From the first state that shows the cause (a trip, a fault), every applied torque is zero.
    bool flagged = false;
    double peak = 0.0;
    for (const auto& s : states) {
      peak = std::max(peak, std::fabs(s->torque_applied));
      if (s->fault_bits & (YokeState::FAULT_SAFETY_TRIP | YokeState::FAULT_DRIVE | YokeState::FAULT_SENSOR)) flagged = true;
      if (flagged) {
        EXPECT_EQ(s->torque_applied, 0.0) << "cycle " << s->cycle;
      }
    }
    if (max_torque >= 0.0) {
      EXPECT_LE(peak, max_torque) << "torque applied before the stop";
    }
    EXPECT_EQ(states.back()->torque_applied, 0.0);
    return;
  }

  ASSERT_TRUE(starts(last, "done:")) << last;
  ASSERT_TRUE(fs::exists(plant_yaml));
  const YAML::Node id = YAML::LoadFile(plant_yaml);
  const YAML::Node truth = YAML::LoadFile(truth_file)["plant"];
  struct Key {
    const char* name;
    double relative, absolute;
  };
  const Key keys[] = {{"k", 0.03, 0}, {"Jm", 0.03, 0}, {"Jy", 0.03, 0}, {"f", 0.10, 0}, {"motor_kt", 0.02, 0},
                      {"coulomb_friction", 0.0, 0.03}, {"torque_offset", 0.0, 0.01}};
  for (const Key& k : keys) {
    if (!truth[k.name]) continue;
    if (std::string(k.name) == "torque_offset" && !check_offset) continue;
    if (!check_keys.empty() && (" " + check_keys + " ").find(" " + std::string(k.name) + " ") == std::string::npos) continue;
    const double t = truth[k.name].as<double>(), v = id["plant"][k.name].as<double>();
    const double lo = id["intervals"][k.name][0].as<double>(), hi = id["intervals"][k.name][1].as<double>();
    const double tol = k.relative > 0 ? k.relative * std::fabs(t) : k.absolute;
    std::printf("%-17s truth %10.5f identified %10.5f [%10.5f, %10.5f] error %+6.2f %%\n", k.name, t, v, lo, hi,
                100.0 * (v - t) / (t != 0.0 ? std::fabs(t) : 1.0));
    EXPECT_NEAR(v, t, tol) << k.name;
    EXPECT_LE(lo, t) << k.name << ": the 95 % interval misses the truth";
    EXPECT_GE(hi, t) << k.name << ": the 95 % interval misses the truth";
  }
  const std::string verdict = id["verdict"].as<std::string>();
  std::printf("verdict:\n%s", verdict.c_str());
  if (!verdict_contains.empty()) {
    EXPECT_NE(verdict.find(verdict_contains), std::string::npos) << "the verdict does not name '" << verdict_contains << "'";
  }
  std::string bag;
  if (pnh.getParam("bag", bag)) {
    EXPECT_TRUE(waitUntil([&] { return fs::exists(bag) && fs::file_size(bag) > 1000000; }, 10.0)) << bag;
  }
  // The drive was disabled at the end, in an orderly way (no trip).
  const auto states = hw.snapshot();
  ASSERT_FALSE(states.empty());
  for (const auto& s : states) EXPECT_EQ(s->fault_bits & YokeState::FAULT_SAFETY_TRIP, 0u) << "cycle " << s->cycle;
}

ACTIVE_YOKE_ROSTEST_MAIN("identify_test")
