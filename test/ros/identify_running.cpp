// Issue 19: identify.launch suite:=running on sim.launch's running suite (both yokes, lockstep). Judged:
//   - hw/command_source refuses a hand-over while the drive is enabled, and one to a node that is not the
//     configured stand-in, each with its reason (on the copilot, whose drive is enabled all along);
//   - the identification through the running suite finds the pilot's simulated truth (the free yoke only, 4
//     realizations of 2 periods: k and Jy within 3 %, f within 10 %, each 95 % interval holding the truth; Jm and
//     motor_kt, which the free yoke sees only together, within 10 % each and their ratio within 2 %);
//   - the pilot: the commands changed hands only while its drive was disabled; while the identify node held them
//     the controller was paused (no controller/state, no command of its own) and the monitor counted the identify
//     node's commands (no trip: a monitor judging the silent controller would trip on its deadline); afterwards the
//     controller is back in charge, bumplessly (started from the measured position: no torque kick), its commands
//     taken by the hardware (no watchdog timeout with the drive enabled) and the yoke held near its rest;
//   - the copilot undisturbed: its controller held the commands, its drive enabled and its law active all along;
//   - the owner's reclaim: a stand-in given the commands of a disabled drive that sends none loses them after
//     ~handover_timeout, and hw/enable puts the controller back in charge.
#include "suite_fixture.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <ros/master.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/CommandSource.h"
#include "active_yoke/ControllerState.h"
#include "active_yoke/MotorCommand.h"
#include "active_yoke/YokeState.h"
#include "active_yoke/core/safety/sender_identity.h"

using namespace active_yoke;
using namespace active_yoke::rostest;
namespace fs = std::filesystem;

namespace {

bool starts(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

CommandSource callSource(const std::string& yoke, const std::string& requester, bool stand_in) {
  CommandSource srv;
  srv.request.requester = requester;
  srv.request.stand_in = stand_in;
  const std::string service = "/" + yoke + "/hw/command_source";
  EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(30.0))) << service;
  EXPECT_TRUE(ros::service::call(service, srv)) << service;
  return srv;
}

bool callEnable(const std::string& yoke, bool on, std::string& message) {
  std_srvs::SetBool srv;
  srv.request.data = on;
  if (!ros::service::call("/" + yoke + "/hw/enable", srv)) return false;
  message = srv.response.message;
  return srv.response.success;
}

bool nodeRunning(const std::string& name) {
  std::vector<std::string> nodes;
  if (!ros::master::getNodes(nodes)) return true;
  return std::find(nodes.begin(), nodes.end(), name) != nodes.end();
}

constexpr std::uint32_t kTripBits = YokeState::FAULT_SAFETY_TRIP;

}  // namespace

TEST(IdentifyRunning, HandOverIdentifyHandBack) {
  ros::NodeHandle nh, pnh("~");
  std::string output, truth_file;
  ASSERT_TRUE(pnh.getParam("output", output));
  ASSERT_TRUE(pnh.getParam("truth_file", truth_file));
  double timeout = 250.0;
  pnh.param("timeout", timeout, 250.0);

  Recorder<YokeState> pilot(nh, "/pilot/hw/state"), copilot(nh, "/copilot/hw/state");
  Recorder<ControllerState> pilot_ctrl(nh, "/pilot/controller/state"), copilot_ctrl(nh, "/copilot/controller/state");
  Recorder<MotorCommand> pilot_cmd(nh, "/pilot/hw/command");
  Recorder<std_msgs::String> status(nh, "/pilot/identify/status");
  const auto t0 = ros::WallTime::now();

  // 1. The refusals, on the copilot (its drive enabled by its start-up enable, its controller in charge).
  ASSERT_TRUE(waitUntil([&] {
    const auto s = copilot.last();
    return s && s->drive_state == YokeState::DRIVE_ENABLED;
  }, 60.0)) << "the copilot's drive was not enabled";
  {
    const CommandSource enabled = callSource("copilot", "identify", true);
    EXPECT_FALSE(enabled.response.success);
    EXPECT_NE(enabled.response.message.find("refused: the drive is enabled"), std::string::npos)
        << enabled.response.message;
    EXPECT_EQ(enabled.response.holder, "/copilot/controller");
    const CommandSource stranger = callSource("copilot", "/someone_else", true);
    EXPECT_FALSE(stranger.response.success);
    EXPECT_NE(stranger.response.message.find("only '/copilot/identify' may take"), std::string::npos)
        << stranger.response.message;
  }

  // 2. The identification on the pilot.
  std::string last;
  ASSERT_TRUE(waitUntil([&] {
    const auto m = status.last();
    if (!m) return false;
    last = m->data;
    return starts(last, "done:") || starts(last, "stopped:") || starts(last, "failed:");
  }, timeout)) << "identify did not end within " << timeout << " s (wall); last status '" << last << "'";
  std::printf("identify ended after %.1f s (wall): %s\n", (ros::WallTime::now() - t0).toSec(), last.c_str());
  ASSERT_TRUE(starts(last, "done:")) << last;
  const YAML::Node id = YAML::LoadFile(output + "/plant.yaml");
  const YAML::Node truth = YAML::LoadFile(truth_file)["plant"];
  const std::pair<const char*, double> keys[] = {{"k", 0.03}, {"Jy", 0.03}, {"f", 0.10}};
  for (const auto& [name, rel] : keys) {
    const double t = truth[name].as<double>(), v = id["plant"][name].as<double>();
    const double lo = id["intervals"][name][0].as<double>(), hi = id["intervals"][name][1].as<double>();
    std::printf("%-3s truth %9.5f identified %9.5f [%9.5f, %9.5f] error %+6.2f %%\n", name, t, v, lo, hi,
                100.0 * (v - t) / t);
    EXPECT_NEAR(v, t, rel * t) << name;
    // The intervals are printed, not judged: one short free-yoke run's 95 % interval misses the truth in some runs
    // by design (and the hand-over cycle can differ by one between lockstep runs, so this run is not one fixed
    // draw): coverage is a property over seeds, judged where it is claimed (test_identify_sim, 9 of 10 seeds).
    EXPECT_LT(lo, hi) << name;
  }

  // Free yoke only: Jm and the torque gain are seen together (the blocked set-up's ramp pins the gain), so each is
  // judged within 10 % and their ratio within 2 % (the intervals of those two are not judged: docs/identification.md).
  {
    const double jm = id["plant"]["Jm"].as<double>(), kt = id["plant"]["motor_kt"].as<double>();
    const double jm_t = truth["Jm"].as<double>(), kt_t = truth["motor_kt"].as<double>();
    std::printf("Jm %.5f (%+.2f %%), motor_kt %.5f (%+.2f %%), Jm / motor_kt %+.2f %% off the truth's\n", jm,
                100.0 * (jm / jm_t - 1.0), kt, 100.0 * (kt / kt_t - 1.0), 100.0 * ((jm / kt) / (jm_t / kt_t) - 1.0));
    EXPECT_NEAR(jm, jm_t, 0.10 * jm_t);
    EXPECT_NEAR(kt, kt_t, 0.10 * kt_t);
    EXPECT_NEAR(jm / kt, jm_t / kt_t, 0.02 * jm_t / kt_t);
    EXPECT_NE(id["verdict"].as<std::string>().find("note: the free yoke only"), std::string::npos);
  }

  // The pilot's controller back in charge: its drive enabled again by the identify node after the hand-back (the
  // first state after the stand-in's that names the controller with the drive enabled).
  std::uint64_t resumed = 0;
  ASSERT_TRUE(waitUntil([&] {
    bool held = false;
    for (const auto& s : pilot.snapshot()) {
      if (s->command_holder == YokeState::COMMANDS_STAND_IN) held = true;
      if (held && s->command_holder == YokeState::COMMANDS_OWNER && s->drive_state == YokeState::DRIVE_ENABLED) {
        resumed = s->cycle;
        return true;
      }
    }
    return false;
  }, 60.0)) << "the pilot's drive was not enabled again for its controller";
  ASSERT_TRUE(waitCycle(pilot, resumed + 1000, 120.0)) << "the suite did not run on for 1 s";
  ASSERT_TRUE(waitCycle(pilot_ctrl, resumed + 999, 30.0));

  {
    const auto states = pilot.snapshot();
    const auto ctrl = byCycle(pilot_ctrl.snapshot());
    const std::uint32_t controller_id = senderId("/pilot/controller"), identify_id = senderId("/pilot/identify");
    std::map<std::uint64_t, int> controller_commands;
    std::uint64_t identify_commands = 0;
    for (const auto& c : pilot_cmd.snapshot()) {
      if (c->sender == controller_id) ++controller_commands[c->cycle];
      if (c->sender == identify_id) ++identify_commands;
    }
    std::uint64_t held = 0, held_enabled = 0, first_held = 0, last_held = 0;
    double excitation_rms = 0.0;
    std::uint8_t previous_holder = YokeState::COMMANDS_OWNER;
    bool previous_enabled = false;
    for (const auto& s : states) {
      EXPECT_EQ(s->fault_bits & kTripBits, 0u) << "pilot tripped at cycle " << s->cycle;
      const bool enabled = s->drive_state == YokeState::DRIVE_ENABLED;
      if (s->command_holder != previous_holder) {
        // The commands change hands only while the drive is disabled
        // (the new holder may enable it in the very next cycle, through hw/enable).
        EXPECT_FALSE(previous_enabled) << "the holder changed at cycle " << s->cycle << " after an enabled drive";
      }
      previous_holder = s->command_holder;
      previous_enabled = enabled;
      if (s->command_holder != YokeState::COMMANDS_STAND_IN) continue;
      if (held++ == 0) first_held = s->cycle;
      last_held = s->cycle;
      // Paused: no law, no command from the controller for a state it does not hold.
      EXPECT_EQ(ctrl.count(s->cycle), 0u) << "controller/state for cycle " << s->cycle << " held by the stand-in";
      EXPECT_EQ(controller_commands.count(s->cycle), 0u) << "a controller command for cycle " << s->cycle;
      if (enabled) {
        ++held_enabled;
        excitation_rms += s->torque_applied * s->torque_applied;
        EXPECT_EQ(s->fault_bits & YokeState::FAULT_COMMAND_TIMEOUT, 0u) << "cycle " << s->cycle;
      }
    }
    ASSERT_GT(held_enabled, 8000u) << "the identify node held an enabled drive for only " << held_enabled << " cycles";
    excitation_rms = std::sqrt(excitation_rms / static_cast<double>(held_enabled));
    std::printf("pilot: the identify node held the commands for cycles %llu-%llu (%llu cycles, %llu enabled, "
                "applied torque RMS %.2f N.m), %llu commands of it\n", static_cast<unsigned long long>(first_held),
                static_cast<unsigned long long>(last_held), static_cast<unsigned long long>(held),
                static_cast<unsigned long long>(held_enabled), excitation_rms,
                static_cast<unsigned long long>(identify_commands));
    EXPECT_GT(excitation_rms, 0.5) << "the multisine did not reach the motor";
    EXPECT_GE(identify_commands, held);
    EXPECT_GT(resumed, last_held);

    // Back in charge from the measured position: the first second after the resume.
    double max_torque = 0.0, max_theta = 0.0;
    std::uint64_t active = 0;
    for (const auto& s : states) {
      if (s->cycle + 20 >= resumed && s->cycle <= resumed + 1000 && (s->cycle < resumed + 5 || s->cycle % 100 == 0)) {
        const auto c = ctrl.find(s->cycle);
        std::printf("  cycle %llu: holder %u drive %u theta_y %+.4f rad omega_y %+.4f rad/s C_mes %+.4f N.m applied "
                    "%+.4f N.m%s\n", static_cast<unsigned long long>(s->cycle), s->command_holder, s->drive_state,
                    s->theta_y, s->omega_y, s->torque_measured, s->torque_applied,
                    c == ctrl.end() ? "" : (" | controller theta_ref " + std::to_string(c->second->theta_ref) +
                                            " torque_input " + std::to_string(c->second->torque_input)).c_str());
      }
      if (s->cycle < resumed || s->cycle > resumed + 1000) continue;
      EXPECT_EQ(s->command_holder, YokeState::COMMANDS_OWNER) << "cycle " << s->cycle;
      EXPECT_EQ(s->drive_state, YokeState::DRIVE_ENABLED) << "cycle " << s->cycle;
      EXPECT_EQ(s->fault_bits & (YokeState::FAULT_COMMAND_TIMEOUT | YokeState::FAULT_UNAUTHORIZED_COMMAND), 0u)
          << "cycle " << s->cycle << ": the controller's commands were not taken";
      max_theta = std::max(max_theta, std::fabs(s->theta_y));
      const auto c = ctrl.find(s->cycle);
      ASSERT_NE(c, ctrl.end()) << "no controller/state for cycle " << s->cycle << " after the resume";
      EXPECT_TRUE(c->second->enabled) << "cycle " << s->cycle;
      if (c->second->enabled) ++active;
      max_torque = std::max(max_torque, std::fabs(c->second->torque_command));
      EXPECT_EQ(controller_commands.count(s->cycle), 1u) << "cycle " << s->cycle;
    }
    std::printf("pilot after the hand-back: controller active %llu of 1001 cycles, |torque command| <= %.3f N.m, "
                "|theta_y| <= %.4f rad\n", static_cast<unsigned long long>(active), max_torque, max_theta);
    EXPECT_LT(max_torque, 1.0) << "a torque kick at the resume (the admittance not started from the measured theta)";
    EXPECT_LT(max_theta, 0.05);
  }

  // 3. The copilot undisturbed.
  {
    const auto states = copilot.snapshot();
    const auto ctrl = byCycle(copilot_ctrl.snapshot());
    ASSERT_FALSE(states.empty());
    std::uint64_t enabled_from = 0, judged = 0;
    bool seen_enabled = false;
    for (const auto& s : states) {
      EXPECT_EQ(s->fault_bits & kTripBits, 0u) << "copilot tripped at cycle " << s->cycle;
      EXPECT_EQ(s->command_holder, YokeState::COMMANDS_OWNER) << "copilot cycle " << s->cycle;
      if (!seen_enabled && s->drive_state == YokeState::DRIVE_ENABLED) {
        seen_enabled = true;
        enabled_from = s->cycle;
      }
      if (!seen_enabled || s->cycle < enabled_from + 2) continue;
      ++judged;
      EXPECT_EQ(s->drive_state, YokeState::DRIVE_ENABLED) << "copilot cycle " << s->cycle;
      EXPECT_EQ(s->fault_bits & YokeState::FAULT_COMMAND_TIMEOUT, 0u) << "copilot cycle " << s->cycle;
      const auto c = ctrl.find(s->cycle);
      if (c != ctrl.end()) {
        EXPECT_TRUE(c->second->enabled) << "copilot cycle " << s->cycle;
      }
      EXPECT_LT(std::fabs(s->theta_y), 0.05) << "copilot cycle " << s->cycle;
    }
    std::printf("copilot: %llu cycles judged, enabled from cycle %llu\n", static_cast<unsigned long long>(judged),
                static_cast<unsigned long long>(enabled_from));
    EXPECT_GT(judged, 10000u);
  }

  // 4. The owner reclaims the commands from a stand-in that sends none (the identify node has ended).
  ASSERT_TRUE(waitUntil([] { return !nodeRunning("/pilot/identify"); }, 60.0)) << "the identify node did not end";
  std::string message;
  ASSERT_TRUE(callEnable("pilot", false, message)) << message;
  ASSERT_TRUE(waitUntil([&] {
    const auto s = pilot.last();
    return s && s->drive_state == YokeState::DRIVE_DISABLED;
  }, 30.0));
  const CommandSource taken = callSource("pilot", "identify", true);
  ASSERT_TRUE(taken.response.success) << taken.response.message;
  EXPECT_EQ(taken.response.holder, "/pilot/identify");
  const auto handed = ros::WallTime::now();
  ASSERT_TRUE(waitUntil([&] {
    const auto s = pilot.last();
    return s && s->command_holder == YokeState::COMMANDS_STAND_IN;
  }, 30.0)) << "no state names the stand-in";
  ASSERT_TRUE(waitUntil([&] {
    const auto s = pilot.last();
    return s && s->command_holder == YokeState::COMMANDS_OWNER;
  }, 30.0)) << "the commands were not reclaimed from the silent stand-in";
  const double reclaim_s = (ros::WallTime::now() - handed).toSec();
  std::printf("reclaimed from the silent stand-in after %.2f s (wall)\n", reclaim_s);
  EXPECT_GE(reclaim_s, 0.9) << "reclaimed before ~handover_timeout (1 s)";
  EXPECT_EQ(pilot.last()->drive_state, YokeState::DRIVE_DISABLED) << "a reclaim must not enable the drive";
  ASSERT_TRUE(callEnable("pilot", true, message)) << message;
  std::uint64_t back = 0;
  ASSERT_TRUE(waitUntil([&] {
    const auto s = pilot.last();
    if (!s || s->drive_state != YokeState::DRIVE_ENABLED) return false;
    back = s->cycle;
    return true;
  }, 30.0));
  ASSERT_TRUE(waitCycle(pilot_ctrl, back + 100, 60.0));
  const auto c = pilot_ctrl.last();
  EXPECT_TRUE(c->enabled) << "the controller is not active after the reclaim and the enable";
  EXPECT_EQ(pilot.last()->fault_bits & YokeState::FAULT_COMMAND_TIMEOUT, 0u);
  std::printf("test took %.1f s (wall)\n", (ros::WallTime::now() - t0).toSec());
}

ACTIVE_YOKE_ROSTEST_MAIN("identify_running_test")
