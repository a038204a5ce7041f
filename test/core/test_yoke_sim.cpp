// The sec. 3.2 step test as shipped (config/scenarios/free_step.yaml + config/yoke.yaml), checked against the
// closed-form step response of Yref, and the yoke_sim command line (exit codes, CSV contract).
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "active_yoke/core/config.h"
#include "active_yoke/core/simulator.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;
const double kPi = 3.14159265358979323846;

std::vector<ay::SimSample> runScenario(const std::string& scenario_path) {
  const ay::ScenarioConfig sc = ay::loadScenarioConfig(scenario_path);
  const ay::YokeConfig yoke = ay::applyOverrides(ay::loadYokeConfig(kRoot + "/config/yoke.yaml"), sc.yoke_overrides,
                                                 scenario_path);
  ay::SimulatorConfig cfg;
  cfg.plant = ay::makePlantSimConfig(yoke, sc.sensors);
  cfg.control = ay::makeControlLawConfig(yoke);
  ay::Simulator sim(cfg, sc.pilot, ay::makeController(sc.controller, yoke.samplePeriod()), sc.admittance);
  sim.setExternalTorque(sc.external_torque);
  return sim.run(sc.duration);
}

TEST(FreeStepScenario, FollowsTheClosedFormStepResponseOfYref) {
  const std::string path = kRoot + "/config/scenarios/free_step.yaml";
  const ay::ScenarioConfig sc = ay::loadScenarioConfig(path);
  const double Ja = sc.admittance.Ja, Da = sc.admittance.Da, Ka = sc.admittance.Ka;
  const double wn = std::sqrt(Ka / Ja), zeta = Da / (2.0 * std::sqrt(Ka * Ja));
  ASSERT_LT(zeta, 1.0);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double step_time = sc.external_torque.components().at(0).t_start;
  const double amplitude = sc.external_torque.components().at(0).amplitude;

  const std::vector<ay::SimSample> s = runScenario(path);
  ASSERT_FALSE(s.empty());
  // Final value 1 / Ka (per N.m): mean over the last second, within 2 %.
  double sum = 0.0;
  int n = 0;
  for (const ay::SimSample& x : s) {
    if (x.t >= sc.duration - 1.0) {
      sum += x.theta_y;
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  const double final_value = amplitude / Ka;
  EXPECT_NEAR(sum / n, final_value, 0.02 * final_value);

  // Second-order step response: peak (1 + exp(-pi zeta / sqrt(1 - zeta^2))) / Ka at pi / wd after the step.
  std::size_t ipk = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].theta_y > s[ipk].theta_y) ipk = i;
  }
  const double peak = final_value * (1.0 + std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)));
  EXPECT_NEAR(s[ipk].theta_y, peak, 0.02 * peak);
  EXPECT_NEAR(s[ipk].t - step_time, kPi / wd, 0.03 * kPi / wd);
}

// ---------------------------------------------------------------- the command-line tool

fs::path yokeSimExecutable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path() / "yoke_sim";
}

struct ToolRun {
  int status = -1;
  std::string output;
};

ToolRun runTool(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / "active_yoke_yoke_sim_test.out";
  const std::string cmd = yokeSimExecutable().string() + " " + args + " > " + out.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  fs::remove(out);
  return r;
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

class YokeSimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(yokeSimExecutable())) GTEST_SKIP() << "yoke_sim not built next to this test";
    dir_ = fs::temp_directory_path() / ("active_yoke_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(YokeSimCli, FreeStepWritesTheCsvContractAndSettlesAtOneOverKa) {
  const fs::path csv = dir_ / "run.csv";
  const ToolRun r = runTool(kRoot + "/config/scenarios/free_step.yaml --csv " + csv.string() + " --Ka 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("diverged            : no"), std::string::npos) << r.output;
  std::ifstream f(csv);
  std::string header, line, last;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("t,theta_y,theta_m,theta_ref,torque_measured,torque_command,motor_current", 0), 0u) << header;
  std::size_t rows = 0;
  while (std::getline(f, line)) {
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 30000u);  // 30 s at 1 kHz
  const double theta_y = std::stod(last.substr(last.find(',') + 1));
  EXPECT_NEAR(theta_y, 0.5, 0.02 * 0.5);  // 1 N.m / (Ka = 2 N.m/rad)
}

TEST_F(YokeSimCli, ConfigErrorExitsWithOneAndPrintsTheLoaderMessage) {
  const fs::path scenario = dir_ / "bad.yaml";
  writeFile(scenario, "name: bad\nduration: 1\ncontroller: " + kRoot +
                          "/config/controllers/pd.yaml\nadmittance: {Ja: 1, Dq: 0.4}\n");
  const ToolRun r = runTool(scenario.string() + " --config " + kRoot + "/config/yoke.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unknown key 'admittance.Dq'; allowed keys in 'admittance': Ja, Da, Ka, mode"),
            std::string::npos)
      << r.output;
}

TEST_F(YokeSimCli, AdmittanceOutsideTheYokeLimitsIsAConfigError) {
  const ToolRun r = runTool(kRoot + "/config/scenarios/free_step.yaml --Ja 0.001 --duration 0.1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("admittance.Ja = 0.001: must be a finite number in ["), std::string::npos) << r.output;
}

TEST_F(YokeSimCli, DivergenceGivesExitTwoOnlyWithFailOnDiverge) {
  // Ka = Da = 0 leaves Yref = 1 / (Ja s^2): the 1 N.m step from t = 0.5 s drives theta_ref = (t - 0.5)^2 / 2
  // rad, past the 3 rad divergence bound at t = 3 s, and the servo follows it.
  const std::string args = kRoot + "/config/scenarios/free_step.yaml --duration 4 --Ka 0 --Da 0";
  const ToolRun quiet = runTool(args);
  EXPECT_EQ(quiet.status, 0) << quiet.output;
  EXPECT_NE(quiet.output.find("diverged            : yes"), std::string::npos) << quiet.output;
  EXPECT_EQ(runTool(args + " --fail-on-diverge").status, 2);
  // The same run kept below the bound (2.5 s: theta_ref = 2 rad) is not flagged.
  EXPECT_EQ(runTool(kRoot + "/config/scenarios/free_step.yaml --duration 2.5 --Ka 0 --Da 0 --fail-on-diverge").status, 0);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
