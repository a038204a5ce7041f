// The sec. 3.2 step test as shipped (config/scenarios/free_step.yaml + config/yoke.yaml), checked against the
// closed-form step response of Yref, and the yoke_sim command line (exit codes, CSV contract).
#include <sys/wait.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/safety/safety_monitor.h"
#include "active_yoke/core/sim/simulator.h"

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

// The felt admittance of the analysis against a brute-force time run of the tools themselves: a sine of pilot
// torque through `yoke_sim` (shipped config: compensation on, Ja felt 0.1), theta_y and the pilot torque of its CSV
// fitted on (sin, cos, 1) over whole periods, against `yoke_analysis freqresp` (sampled loop) at the same omegas:
// gain and phase within 2 %.
TEST_F(YokeSimCli, SineSweepThroughYokeSimIsTheFeltAdmittanceOfYokeAnalysis) {
  const fs::path analysis = yokeSimExecutable().parent_path() / "yoke_analysis";
  if (!fs::exists(analysis)) GTEST_SKIP() << "yoke_analysis not built next to this test";
  const fs::path fr = dir_ / "fr.csv";
  for (const char* controller : {"pd", "hinf"}) {
    SCOPED_TRACE(controller);
    const std::string ctrl = kRoot + "/config/controllers/" + controller + ".yaml";
    const std::string cmd = analysis.string() + " freqresp --controller " + ctrl + " --Ja 0.1 --Da 0.44 --Ka 1 " +
                            "--w-min 2 --w-max 20 --points 3 --domain discrete --csv " + fr.string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(fr);
    std::string line;
    std::getline(f, line);  // omega_rad_s, ..., closed_mag (8th), closed_phase_deg (9th)
    while (std::getline(f, line)) {
      std::vector<double> v;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
      const double w = v.at(0), mag = v.at(7), phase = v.at(8) * M_PI / 180.0;
      const double period = 2.0 * M_PI / w, settle = 8.0;
      const int periods = static_cast<int>(std::ceil(2.0 / period));
      const fs::path scen = dir_ / "sine.yaml", csv = dir_ / "sine.csv";
      std::ostringstream y;
      y.precision(17);
      y << "name: sine\ncontroller: " << ctrl << "\nadmittance: {Ja: 0.1, Da: 0.44, Ka: 1.0}\nduration: "
        << settle + periods * period << "\npilot:\n  torque:\n    - {shape: sine, t_start: 0.0, duration: 1000.0, "
        << "amplitude: 0.5, frequency_hz: " << w / (2.0 * M_PI) << "}\n";
      writeFile(scen, y.str());
      const ToolRun r = runTool(scen.string() + " --csv " + csv.string());
      ASSERT_EQ(r.status, 0) << r.output;
      ASSERT_NE(r.output.find("monitor trip        : none"), std::string::npos) << r.output;
      std::ifstream c(csv);
      std::getline(c, line);
      std::vector<std::array<double, 3>> rows;
      std::vector<double> theta, torque;
      const double t0 = settle + periods * period - periods * period;
      while (std::getline(c, line)) {
        std::vector<double> x;
        std::stringstream ls(line);
        for (std::string cell; std::getline(ls, cell, ',');) x.push_back(std::stod(cell));
        if (x[0] < t0) continue;
        rows.push_back({std::sin(w * x[0]), std::cos(w * x[0]), 1.0});
        theta.push_back(x[1]);   // theta_y
        torque.push_back(x[7]);  // pilot_torque
      }
      Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), 3);
      Eigen::VectorXd th(X.rows()), tq(X.rows());
      for (Eigen::Index i = 0; i < X.rows(); ++i) {
        X.row(i) << rows[i][0], rows[i][1], rows[i][2];
        th(i) = theta[i];
        tq(i) = torque[i];
      }
      const auto qr = X.colPivHouseholderQr();
      const Eigen::Vector3d a = qr.solve(th), b = qr.solve(tq);
      const std::complex<double> sim = std::complex<double>(a(0), a(1)) / std::complex<double>(b(0), b(1));
      const double phase_err = std::abs(std::arg(sim / std::polar(1.0, phase)));
      std::printf("[yoke_sim sine %s w %.3g rad/s] |G| %.5g vs freqresp %.5g, phase %.2f vs %.2f deg\n", controller, w,
                  std::abs(sim), mag, std::arg(sim) * 180 / M_PI, phase * 180 / M_PI);
      EXPECT_NEAR(std::abs(sim) / mag, 1.0, 0.02) << "w " << w;
      EXPECT_LT(phase_err, std::max(0.02 * std::abs(phase), 0.2 * M_PI / 180)) << "w " << w;
    }
  }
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

// ---------------------------------------------------------------- the monitor in the loop

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST_F(YokeSimCli, Fig7ClenchTripsTheMonitorAndTheLogShowsTheCut) {
  const fs::path csv = dir_ / "fig7.csv";
  const std::string scenario = kRoot + "/config/scenarios/fig7_clench_pd.yaml";
  const ToolRun r = runTool(scenario + " --csv " + csv.string() + " --fail-on-trip");
  ASSERT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("monitor trip        : t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run continued to the end"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("oscillating         : "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("saturation          : "), std::string::npos) << r.output;

  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> header = splitCsv(line);
  ASSERT_GE(header.size(), 12u);
  EXPECT_EQ(header[10], "tripped");
  EXPECT_EQ(header[11], "monitor_reason");
  std::size_t rows = 0, tripped_rows = 0, first_trip = 0;
  int reason = 0;
  bool monotone = true, zero_after = true;
  int previous = 0;
  while (std::getline(f, line)) {
    const std::vector<std::string> c = splitCsv(line);
    const int tripped = std::stoi(c[10]);
    if (tripped < previous) monotone = false;
    if (tripped && !previous) {
      first_trip = rows;
      reason = std::stoi(c[11]);
    } else if (tripped && std::stod(c[8]) != 0.0) {
      zero_after = false;  // torque_applied after the trip sample
    }
    tripped_rows += static_cast<std::size_t>(tripped);
    previous = tripped;
    ++rows;
  }
  EXPECT_EQ(rows, 15000u);  // the run goes on to the scenario's end
  EXPECT_GT(tripped_rows, 0u);
  EXPECT_EQ(first_trip + tripped_rows, rows);
  EXPECT_TRUE(monotone);
  EXPECT_TRUE(zero_after);
  EXPECT_TRUE(reason == static_cast<int>(ay::TripReason::kPeakCurrent) ||
              reason == static_cast<int>(ay::TripReason::kInstability))
      << reason;
  EXPECT_NE(r.output.find(ay::tripReasonName(static_cast<ay::TripReason>(reason))), std::string::npos) << r.output;

  // --stop-on-trip ends the log at the trip sample; without --fail-on-trip the trip is not an error.
  const fs::path cut = dir_ / "cut.csv";
  const ToolRun s = runTool(scenario + " --csv " + cut.string() + " --stop-on-trip");
  EXPECT_EQ(s.status, 0) << s.output;
  EXPECT_NE(s.output.find("(" + std::to_string(first_trip + 1) + " rows)"), std::string::npos) << s.output;
}

TEST_F(YokeSimCli, NoMonitorKeepsThePreviousRunAndSaysTheLoopOscillates) {
  const fs::path csv = dir_ / "bare.csv";
  const ToolRun r =
      runTool(kRoot + "/config/scenarios/fig7_clench_pd.yaml --no-monitor --fail-on-trip --csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("monitor             : disabled (--no-monitor)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("oscillating         : yes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("diverged            : no"), std::string::npos) << r.output;
  // The log is the bare simulator's run, sample for sample (compared on theta_y, with %.9g).
  const std::vector<ay::SimSample> bare = runScenario(kRoot + "/config/scenarios/fig7_clench_pd.yaml");
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::size_t i = 0;
  bool same = true;
  while (std::getline(f, line) && i < bare.size()) {
    const std::vector<std::string> c = splitCsv(line);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", bare[i].theta_y);
    if (c[1] != buf || c[10] != "0" || c[11] != "0") same = false;
    ++i;
  }
  EXPECT_EQ(i, bare.size());
  EXPECT_TRUE(same) << "first difference at row " << i;
}

TEST_F(YokeSimCli, FreeStepDoesNotTrip) {
  const ToolRun r = runTool(kRoot + "/config/scenarios/free_step.yaml --fail-on-trip");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("monitor trip        : none"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("oscillating         : no"), std::string::npos) << r.output;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
