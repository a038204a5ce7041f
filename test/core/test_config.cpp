// The configuration loader: every kind of validation error names the key, the value and what is allowed;
// the shipped files load with the values printed in the paper; the factories build what is configured.
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/config/server_tree_check.h"

namespace ay = active_yoke;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

// A complete, valid yoke config; tests replace or add one line.
const std::string kYoke = R"(
plant: {k: 800, f: 2.5, Jm: 0.16, Jy: 0.03, gear_ratio: 100}
rate_hz: 1000
motor_kt: 0.1
)";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ay::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

std::string yokeError(const std::string& yaml) {
  return errorOf([&] { ay::parseYokeConfig(YAML::Load(yaml), "y.yaml"); });
}
std::string controllerError(const std::string& yaml) {
  return errorOf([&] { ay::parseControllerConfig(YAML::Load(yaml), "c.yaml"); });
}
// Scenario parsed as if it were a file in the repository root (the tests run there).
std::string scenarioError(const std::string& yaml) {
  return errorOf([&] { ay::parseScenarioConfig(YAML::Load(yaml), "s.yaml"); });
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text) << "\nexpected part: " << (part)

const std::string kPdController = "config/controllers/pd.yaml";
const std::string kScenarioHead = "name: t\nduration: 1\ncontroller: " + kPdController + "\n";

const std::string kStateSpace = R"(
type: state_space
state_space:
  domain: continuous
  A: [[-1, 0], [0, -2]]
  B: [[1, 0, 0], [0, 1, 0]]
  C: [[1, 1]]
  D: [[0, 0, 0]]
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// ---------------------------------------------------------------- yoke.yaml value errors

TEST(ConfigYoke, NonPositiveValueMessageNamesKeyValueRangeAndUnit) {
  EXPECT_EQ(yokeError(replaced(kYoke, "k: 800", "k: -3")), "y.yaml: plant.k = -3: must be a finite number > 0 [N.m/rad]");
}

TEST(ConfigYoke, NonFiniteValueIsRefused) {
  EXPECT_EQ(yokeError(replaced(kYoke, "k: 800", "k: .nan")),
            "y.yaml: plant.k = .nan: must be a finite number > 0 [N.m/rad]");
  EXPECT_EQ(yokeError(replaced(kYoke, "rate_hz: 1000", "rate_hz: .inf")),
            "y.yaml: rate_hz = .inf: must be a finite number in [100, 10000] [Hz]");
  EXPECT_EQ(yokeError(replaced(kYoke, "rate_hz: 1000", "rate_hz: 1e6")),
            "y.yaml: rate_hz = 1e6: must be a finite number in [100, 10000] [Hz]");
  EXPECT_EQ(yokeError(kYoke + "safety: {state_timeout: 0.001}\n"),
            "y.yaml: safety.state_timeout = 0.001: must be a finite number in [0.002, 0.1] [s]");
}

TEST(ConfigYoke, NegativeWhereNonNegativeIsRequired) {
  EXPECT_EQ(yokeError(replaced(kYoke, "f: 2.5", "f: -0.1")),
            "y.yaml: plant.f = -0.1: must be a finite number >= 0 [N.m.s/rad]");
  EXPECT_EQ(yokeError(kYoke + "fade_in_time: -1\n"), "y.yaml: fade_in_time = -1: must be a finite number >= 0 [s]");
}

TEST(ConfigYoke, ZeroIsNotPositive) {
  EXPECT_EQ(yokeError(replaced(kYoke, "motor_kt: 0.1", "motor_kt: 0")),
            "y.yaml: motor_kt = 0: must be a finite number > 0 [N.m/A]");
}

TEST(ConfigYoke, WrongTypeForNumber) {
  EXPECT_EQ(yokeError(replaced(kYoke, "k: 800", "k: stiff")),
            "y.yaml: plant.k = stiff: must be a finite number > 0 [N.m/rad]");
  EXPECT_EQ(yokeError(replaced(kYoke, "k: 800", "k: [1, 2]")),
            "y.yaml: plant.k = <a list>: must be a finite number > 0 [N.m/rad]");
  EXPECT_EQ(yokeError(kYoke + "torque_limit: true\n"),
            "y.yaml: torque_limit = true: must be a finite number > 0 [N.m]");
}

TEST(ConfigYoke, IntegerKeysRefuseFractionsAndOutOfRange) {
  EXPECT_EQ(yokeError(kYoke + "command_delay: 1.5\n"),
            "y.yaml: command_delay = 1.5: must be an integer in [0, 1000] [samples]");
  EXPECT_EQ(yokeError(kYoke + "command_delay: -1\n"),
            "y.yaml: command_delay = -1: must be an integer in [0, 1000] [samples]");
  EXPECT_EQ(yokeError(kYoke + "safety: {watchdog_cycles: 0}\n"),
            "y.yaml: safety.watchdog_cycles = 0: must be an integer in [1, 50] [cycles]");
  // 100 s of held torque is not a watchdog: bounded in time at the configured rate.
  EXPECT_EQ(yokeError(kYoke + "safety: {watchdog_cycles: 100000}\n"),
            "y.yaml: safety.watchdog_cycles = 100000: must be an integer in [1, 50] [cycles]");
  EXPECT_EQ(yokeError(kYoke + "safety: {deadline_miss_cycles: 101}\n"),
            "y.yaml: safety.deadline_miss_cycles = 101: must be an integer in [1, 100] [cycles]");
}

TEST(ConfigYoke, DuplicateKeyIsRefused) {
  // YAML itself takes either value silently; a bench configuration must not.
  EXPECT_EQ(yokeError(kYoke + "torque_limit: 5\ntorque_limit: 50\n"),
            "y.yaml: key 'torque_limit' appears twice");
  EXPECT_EQ(yokeError(kYoke + "safety: {theta_max: 1.0, theta_max: 9.0}\n"),
            "y.yaml: key 'safety.theta_max' appears twice");
}

// Issue 18 (minor): the limits have upper bounds, and a start-up smoothing_time is held to the live floor.
TEST(ConfigYoke, SafetyLimitsHaveUpperBoundsAndSmoothingTimeItsLiveFloor) {
  EXPECT_EQ(yokeError(kYoke + "safety: {peak_tolerance_time: 5}\n"),
            "y.yaml: safety.peak_tolerance_time = 5: must be a finite number in [0, 0.1] [s]");
  EXPECT_EQ(yokeError(kYoke + "safety: {i2t_time_constant: 3600}\n"),
            "y.yaml: safety.i2t_time_constant = 3600: must be a finite number in (0, 60] [s]");
  EXPECT_EQ(yokeError(kYoke + "smoothing_time: 0\n"),
            "y.yaml: smoothing_time = 0: must be a finite number in [0.05, 10] [s]");
}

// Issue 18 (minor): a tree on the parameter server is only what its file says (server_tree_check.h). Launch
// overrides of the file's keys keep their value; a key the file lacks (left by an earlier launch on a persistent
// master) is refused naming it; a list longer than the file's too.
TEST(ServerTreeCheck, ATreeMayOverrideTheFilesKeysButHoldNoOtherKey) {
  const YAML::Node file = YAML::Load(kYoke + "admittance: {Ja: 1.0, compensate_yoke: true}\n"
                                             "safety: {peak_current: 12}\nlist: [1, 2]\n");
  // What rosparam load gives, with the launch's compensate_yoke:=false override: fine.
  EXPECT_NO_THROW(ay::requireTreeKeysInFile(YAML::Load(kYoke + "admittance: {Ja: 1.0, compensate_yoke: false}\n"
                                                               "safety: {peak_current: 12}\nlist: [1, 2]\n"),
                                            "/pilot/yoke_config", file, "y.yaml"));
  // An earlier launch's file had torque_limit and safety.theta_max: this one does not.
  EXPECT_EQ(errorOf([&] {
              ay::requireTreeKeysInFile(YAML::Load(kYoke + "torque_limit: 20\n"), "/pilot/yoke_config", file, "y.yaml");
            }),
            "/pilot/yoke_config/torque_limit: on the parameter server but not in y.yaml (loaded there as "
            "/pilot/yoke_config): a key left by an earlier launch on a persistent master, or a misspelled override; "
            "only the file's keys are configuration (restart the master, or rosparam delete "
            "/pilot/yoke_config/torque_limit)");
  const std::string nested = errorOf([&] {
    ay::requireTreeKeysInFile(YAML::Load(kYoke + "safety: {peak_current: 12, theta_max: 3}\n"), "/pilot/yoke_config",
                              file, "y.yaml");
  });
  EXPECT_EQ(nested.rfind("/pilot/yoke_config/safety/theta_max: on the parameter server but not in y.yaml", 0), 0u)
      << nested;
  const std::string list = errorOf([&] {
    ay::requireTreeKeysInFile(YAML::Load(kYoke + "list: [1, 2, 3]\n"), "/pilot/yoke_config", file, "y.yaml");
  });
  EXPECT_EQ(list.rfind("/pilot/yoke_config/list[2]: on the parameter server but not in y.yaml", 0), 0u) << list;
}

TEST(ConfigYoke, BooleanKeyRefusesOtherWords) {
  EXPECT_EQ(yokeError(kYoke + "tare_on_start: maybe\n"), "y.yaml: tare_on_start = maybe: must be true or false");
}

TEST(ConfigYoke, SectionMustBeAMapping) {
  EXPECT_EQ(yokeError(kYoke + "safety: 3\n"),
            "y.yaml: safety = 3: must be a mapping with keys: peak_current, peak_tolerance_time, "
            "continuous_current, i2t_time_constant, torque_sensor_max, theta_max, omega_max, state_timeout, "
            "deadline_miss_cycles, watchdog_cycles, hard_torque_clamp, sensor_fault_time, verdict_timeout, oscillation, "
            "plausibility");
}

TEST(ConfigYoke, UnknownTopLevelKeyIsNamedWithTheAllowedOnes) {
  const std::string e = yokeError(kYoke + "rate_hx: 500\n");
  EXPECT_CONTAINS(e, "y.yaml: unknown key 'rate_hx'; allowed keys at the top level: plant, rate_hz, command_delay");
  EXPECT_CONTAINS(e, "pilot_envelope");
}

TEST(ConfigYoke, MisspelledNestedKeyIsNotIgnored) {
  EXPECT_CONTAINS(yokeError(kYoke + "safety: {peak_curent: 3}\n"),
                  "y.yaml: unknown key 'safety.peak_curent'; allowed keys in 'safety': peak_current, "
                  "peak_tolerance_time, continuous_current");
  EXPECT_EQ(yokeError(replaced(kYoke, "gear_ratio: 100", "gear_ratio: 100, kk: 1")),
            "y.yaml: unknown key 'plant.kk'; allowed keys in 'plant': k, f, Jm, Jy, gear_ratio");
}

TEST(ConfigYoke, MissingRequiredKeys) {
  EXPECT_EQ(yokeError(replaced(kYoke, "motor_kt: 0.1", "")),
            "y.yaml: missing required key 'motor_kt' (a finite number > 0 [N.m/A])");
  EXPECT_EQ(yokeError("rate_hz: 1000\nmotor_kt: 0.1\n"),
            "y.yaml: missing required key 'plant.k' (a finite number > 0 [N.m/rad])");
}

TEST(ConfigYoke, CrossFieldRules) {
  EXPECT_EQ(yokeError(kYoke + "safety: {peak_current: 4, continuous_current: 5}\n"),
            "y.yaml: safety.continuous_current = 5: must be a finite number <= safety.peak_current = 4 [A]");
  EXPECT_EQ(yokeError(kYoke + "torque_limit: 30\nsafety: {hard_torque_clamp: 25}\n"),
            "y.yaml: torque_limit = 30: must be a finite number <= safety.hard_torque_clamp = 25 [N.m]");
  EXPECT_EQ(yokeError(kYoke + "admittance_limits: {Ja_min: 2, Ja_max: 1}\nadmittance: {Ja: 1.5}\n"),
            "y.yaml: admittance_limits.Ja_min = 2: must be a finite number <= admittance_limits.Ja_max = 1 "
            "[kg.m^2]");
  EXPECT_EQ(yokeError(kYoke + "pilot_envelope: {Dp_min: 3, Dp_max: 1}\n"),
            "y.yaml: pilot_envelope.Dp_min = 3: must be a finite number <= pilot_envelope.Dp_max = 1 [N.m.s/rad]");
  EXPECT_EQ(yokeError(kYoke + "pilot_envelope: {margin_factor: 0.9}\n"),
            "y.yaml: pilot_envelope.margin_factor = 0.9: must be a finite number >= 1 [-]");
}

TEST(ConfigYoke, StartupAdmittanceMustBeInsideTheLimits) {
  EXPECT_EQ(yokeError(kYoke + "admittance: {Ja: 0.01}\n"),
            "y.yaml: admittance.Ja = 0.01: must be a finite number in [0.02, 10] [kg.m^2] (admittance_limits)");
}

TEST(ConfigYoke, MissingOptionalKeysTakeTheStructDefaults) {
  const ay::YokeConfig c = ay::parseYokeConfig(YAML::Load(kYoke), "y.yaml");
  const ay::YokeConfig d;
  EXPECT_EQ(c.command_delay, d.command_delay);
  EXPECT_EQ(c.torque_limit, d.torque_limit);
  EXPECT_EQ(c.safety.peak_current, d.safety.peak_current);
  EXPECT_EQ(c.admittance.Da, d.admittance.Da);
  EXPECT_EQ(c.pilot_envelope.Jp_max, d.pilot_envelope.Jp_max);
}

TEST(ConfigFiles, MissingFileAndSyntaxErrorsNameTheFile) {
  EXPECT_EQ(errorOf([] { ay::loadYokeConfig("/nonexistent/yoke.yaml"); }), "/nonexistent/yoke.yaml: cannot open the file");
  const std::string path = (std::filesystem::temp_directory_path() / "active_yoke_bad_syntax.yaml").string();
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("plant: {k: 800\n", f);
    std::fclose(f);
  }
  EXPECT_CONTAINS(errorOf([&] { ay::loadYokeConfig(path); }), path + ": YAML syntax error");
  std::remove(path.c_str());
}

// ---------------------------------------------------------------- controllers

TEST(ConfigController, BadTypeEnumListsTheChoices) {
  EXPECT_EQ(controllerError("type: lqr\n"), "c.yaml: type = lqr: must be one of: pd, state_space");
}

TEST(ConfigController, MissingTypeIsRequired) {
  EXPECT_EQ(controllerError("pd: {Kp: 1, Kv: 1}\n"), "c.yaml: missing required key 'type' (one of: pd, state_space)");
}

TEST(ConfigController, PdGainsRequiredAndChecked) {
  EXPECT_EQ(controllerError("type: pd\npd: {Kv: 4.8}\n"),
            "c.yaml: missing required key 'pd.Kp' (a finite number >= 0 [N.m/rad])");
  EXPECT_EQ(controllerError("type: pd\npd: {Kp: 150, Kv: 4.8, tau_v: 0}\n"),
            "c.yaml: pd.tau_v = 0: must be a finite number > 0 [s]");
  EXPECT_EQ(controllerError("type: pd\n"), "c.yaml: missing required key 'pd' (the pd controller's parameters)");
}

TEST(ConfigController, SectionOfTheOtherTypeIsRefused) {
  EXPECT_EQ(controllerError("type: pd\npd: {Kp: 1, Kv: 1}\nstate_space: {}\n"),
            "c.yaml: key 'state_space' given but type = pd: remove it or set type: state_space");
}

TEST(ConfigController, NonSquareA) {
  EXPECT_EQ(controllerError(replaced(kStateSpace, "A: [[-1, 0], [0, -2]]", "A: [[-1, 0, 1], [0, -2, 1]]")),
            "c.yaml: state_space.A = <2 x 3 matrix>: must be square, n x n");
}

TEST(ConfigController, WrongBShape) {
  EXPECT_EQ(controllerError(replaced(kStateSpace, "B: [[1, 0, 0], [0, 1, 0]]", "B: [[1, 0], [0, 1]]")),
            "c.yaml: state_space.B = <2 x 2 matrix>: must be 2 x 3 (n = 2 states from A; inputs theta_ref - "
            "theta_y, theta_m, C_mes)");
}

TEST(ConfigController, WrongCAndDShapes) {
  EXPECT_CONTAINS(controllerError(replaced(kStateSpace, "C: [[1, 1]]", "C: [[1, 1, 1]]")),
                  "c.yaml: state_space.C = <1 x 3 matrix>: must be 1 x 2");
  EXPECT_CONTAINS(controllerError(replaced(kStateSpace, "D: [[0, 0, 0]]", "D: [[0, 0]]")),
                  "c.yaml: state_space.D = <1 x 2 matrix>: must be 1 x 3");
}

TEST(ConfigController, RaggedRowsAndNonMatrix) {
  EXPECT_CONTAINS(controllerError(replaced(kStateSpace, "A: [[-1, 0], [0, -2]]", "A: [[-1, 0], [0]]")),
                  "c.yaml: state_space.A = <a list>: must be a matrix written as a list of rows, e.g. [[1, 2], [3, "
                  "4]] with rows of equal length (row 0 has 2 entries, row 1 has 1)");
  EXPECT_CONTAINS(controllerError(replaced(kStateSpace, "A: [[-1, 0], [0, -2]]", "A: 3")),
                  "c.yaml: state_space.A = 3: must be a matrix written as a list of rows");
}

TEST(ConfigController, NonFiniteMatrixEntryIsLocated) {
  EXPECT_EQ(controllerError(replaced(kStateSpace, "A: [[-1, 0], [0, -2]]", "A: [[-1, .nan], [0, -2]]")),
            "c.yaml: state_space.A[0][1] = .nan: must be a finite number");
}

TEST(ConfigController, DomainEnumAndSampleTimeRules) {
  EXPECT_EQ(controllerError(replaced(kStateSpace, "domain: continuous", "domain: analog")),
            "c.yaml: state_space.domain = analog: must be one of: continuous, discrete");
  EXPECT_EQ(controllerError(replaced(kStateSpace, "domain: continuous", "domain: discrete")),
            "c.yaml: missing required key 'state_space.sample_time' (a finite number > 0 [s])");
  EXPECT_EQ(controllerError(replaced(kStateSpace, "domain: continuous", "domain: continuous\n  sample_time: 0.001")),
            "c.yaml: state_space.sample_time = 0.001: must be absent when domain = continuous (the loop period is "
            "used) [s]");
  EXPECT_EQ(controllerError(kStateSpace + "  input_scale: [1, 2]\n"),
            "c.yaml: state_space.input_scale = <a list>: must be a list of 3 finite numbers [-]");
}

TEST(ConfigController, MatrixMissing) {
  EXPECT_EQ(controllerError(replaced(kStateSpace, "D: [[0, 0, 0]]", "")),
            "c.yaml: missing required key 'state_space.D' (a matrix written as a list of rows, e.g. [[1, 2], [3, "
            "4]])");
}

// ---------------------------------------------------------------- scenarios

TEST(ConfigScenario, MissingRequiredKeys) {
  EXPECT_EQ(scenarioError("duration: 1\ncontroller: " + kPdController + "\n"),
            "s.yaml: missing required key 'name' (a string)");
  EXPECT_EQ(scenarioError("name: t\nduration: 1\n"), "s.yaml: missing required key 'controller' (a string)");
  EXPECT_EQ(scenarioError("name: t\ncontroller: " + kPdController + "\n"),
            "s.yaml: missing required key 'duration' (a finite number > 0 [s])");
}

TEST(ConfigScenario, BadControllerReferenceListsWhereItLooked) {
  const std::string e = scenarioError("name: t\nduration: 1\ncontroller: controllers/nope.yaml\n");
  EXPECT_CONTAINS(e, "s.yaml: controller = controllers/nope.yaml: must be an existing controller YAML file");
  EXPECT_CONTAINS(e, "looked for: controllers/nope.yaml");
}

TEST(ConfigScenario, AScenarioOutsideThePackageFindsTheControllerInTheProgramsPackage) {
  // A plan written to /tmp (yoke_feel_test --write-scenario /tmp/plan) names config/controllers/pd.yaml: neither
  // its directory nor any directory above it holds it, the package of the program reading it does.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "active_yoke_scenario_outside";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plan.yaml").string();
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(kScenarioHead.c_str(), f);
    std::fclose(f);
  }
  const auto root = ay::findPackageRootOfThisProgram();
  ASSERT_TRUE(root.has_value()) << "this test runs from the build tree or an install space";
  const ay::ScenarioConfig c = ay::loadScenarioConfig(path);
  EXPECT_EQ(c.controller_file, (std::filesystem::path(*root) / kPdController).lexically_normal().string());
  std::filesystem::remove_all(dir);
}

TEST(ConfigScenario, ErrorInsideTheReferencedControllerNamesThatFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "active_yoke_bad_controller.yaml").string();
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("type: pd\npd: {Kp: -1, Kv: 1}\n", f);
    std::fclose(f);
  }
  EXPECT_EQ(scenarioError("name: t\nduration: 1\ncontroller: " + path + "\n"),
            path + ": pd.Kp = -1: must be a finite number >= 0 [N.m/rad]");
  std::remove(path.c_str());
}

TEST(ConfigScenario, ControllerResolvedAgainstThePackageRoot) {
  // Not found next to the (virtual) scenario file in config/scenarios/, found from the package root.
  const ay::ScenarioConfig s = ay::parseScenarioConfig(
      YAML::Load("name: t\nduration: 1\ncontroller: config/controllers/pd.yaml\n"),
      kRoot + "/config/scenarios/virtual.yaml");
  EXPECT_TRUE(std::filesystem::equivalent(s.controller_file, kRoot + "/config/controllers/pd.yaml"));
  EXPECT_EQ(s.controller.type, ay::ControllerConfig::Type::kPd);
}

TEST(ConfigScenario, AdmittanceModeEnum) {
  EXPECT_EQ(scenarioError(kScenarioHead + "admittance: {mode: maximal}\n"),
            "s.yaml: admittance.mode = maximal: must be one of: normal, minimal");
}

TEST(ConfigScenario, AdmittanceValuesChecked) {
  EXPECT_EQ(scenarioError(kScenarioHead + "admittance: {Ja: 0}\n"),
            "s.yaml: admittance.Ja = 0: must be a finite number > 0 [kg.m^2]");
  EXPECT_EQ(scenarioError(kScenarioHead + "admittance: {Ka: -1}\n"),
            "s.yaml: admittance.Ka = -1: must be a finite number >= 0 [N.m/rad]");
}

TEST(ConfigScenario, TorqueShapeEnum) {
  EXPECT_EQ(scenarioError(kScenarioHead + "pilot: {torque: [{shape: square}]}\n"),
            "s.yaml: pilot.torque[0].shape = square: must be one of: none, step, ramp_hold, sine, chirp, bursts");
  EXPECT_EQ(scenarioError(kScenarioHead + "external_torque: [{amplitude: 1}]\n"),
            "s.yaml: missing required key 'external_torque[0].shape' (one of: none, step, ramp_hold, sine, chirp, "
            "bursts)");
}

TEST(ConfigScenario, TorqueComponentRules) {
  EXPECT_EQ(scenarioError(kScenarioHead + "external_torque: [{shape: chirp, frequency_hz: 1}]\n"),
            "s.yaml: missing required key 'external_torque[0].duration' (a finite number > 0 [s] for a chirp)");
  EXPECT_EQ(scenarioError(kScenarioHead + "external_torque: [{shape: bursts, period: 1, burst_on: 2}]\n"),
            "s.yaml: external_torque[0].burst_on = 2: must be a finite number <= external_torque[0].period = 1 [s]");
  EXPECT_EQ(scenarioError(kScenarioHead + "external_torque: [{shape: sine, frequency_hz: 0}]\n"),
            "s.yaml: external_torque[0].frequency_hz = 0: must be a finite number > 0 [Hz]");
  EXPECT_EQ(scenarioError(kScenarioHead + "external_torque: {shape: step}\n"),
            "s.yaml: external_torque = <a mapping>: must be a list of mappings with keys: shape, t_start, duration, "
            "amplitude, ramp_time, frequency_hz, frequency_end_hz, period, burst_on");
  EXPECT_CONTAINS(scenarioError(kScenarioHead + "external_torque: [{shape: step, amplitud: 1}]\n"),
                  "s.yaml: unknown key 'external_torque[0].amplitud'; allowed keys in 'external_torque[0]': shape");
}

TEST(ConfigScenario, PilotEventRules) {
  EXPECT_EQ(scenarioError(kScenarioHead + "pilot: {events: [{type: sneeze, t: 1}]}\n"),
            "s.yaml: pilot.events[0].type = sneeze: must be one of: clench");
  EXPECT_EQ(scenarioError(kScenarioHead + "pilot: {events: [{type: clench}]}\n"),
            "s.yaml: missing required key 'pilot.events[0].t' (a finite number >= 0 [s])");
  EXPECT_EQ(scenarioError(kScenarioHead + "pilot: {events: [{type: clench, t: 5}, {type: clench, t: 3}]}\n"),
            "s.yaml: pilot.events[1].t = 3: must be a finite number >= pilot.events[0].t = 5 (events in time order) "
            "[s]");
  EXPECT_EQ(scenarioError(kScenarioHead + "pilot: {impedance: {Kp: -5}}\n"),
            "s.yaml: pilot.impedance.Kp = -5: must be a finite number >= 0 [N.m/rad]");
}

TEST(ConfigScenario, SensorRules) {
  EXPECT_EQ(scenarioError(kScenarioHead + "sensors: {torque: {noise_std: -0.1}}\n"),
            "s.yaml: sensors.torque.noise_std = -0.1: must be a finite number >= 0 [N.m]");
  EXPECT_EQ(scenarioError(kScenarioHead + "sensors: {seed: -1}\n"),
            "s.yaml: sensors.seed = -1: must be an integer in [0, 9223372036854775807] [-]");
  EXPECT_EQ(scenarioError(kScenarioHead + "sensors: {seed: 1.5}\n"),
            "s.yaml: sensors.seed = 1.5: must be an integer in [0, 9223372036854775807] [-]");
}

TEST(ConfigScenario, OverridesCheckedAndApplied) {
  EXPECT_EQ(scenarioError(kScenarioHead + "yoke_overrides: {command_delay: 2.5}\n"),
            "s.yaml: yoke_overrides.command_delay = 2.5: must be an integer in [0, 1000] [samples]");
  EXPECT_CONTAINS(scenarioError(kScenarioHead + "yoke_overrides: {plant: {k: 1}}\n"),
                  "s.yaml: unknown key 'yoke_overrides.plant'; allowed keys in 'yoke_overrides': rate_hz");
  const ay::ScenarioConfig s =
      ay::parseScenarioConfig(YAML::Load(kScenarioHead + "yoke_overrides: {command_delay: 3, rate_hz: 500}\n"), "s.yaml");
  const ay::YokeConfig y = ay::applyOverrides(ay::parseYokeConfig(YAML::Load(kYoke), "y.yaml"), s.yoke_overrides, "s.yaml");
  EXPECT_EQ(y.command_delay, 3);
  EXPECT_EQ(y.rate_hz, 500.0);
  EXPECT_EQ(y.torque_limit, ay::YokeConfig{}.torque_limit);  // not overridden
  ay::YokeOverrides too_much;
  too_much.torque_limit = 100.0;
  EXPECT_EQ(errorOf([&] { ay::applyOverrides(y, too_much, "s.yaml"); }),
            "s.yaml: yoke_overrides.torque_limit = 100: must be a finite number <= safety.hard_torque_clamp = 25 [N.m]");
}

// The Fig. 7 scenario runs without yoke compensation (the paper's Ja), whatever the yoke config says; turning it
// on over limits that allow a Ja at or below plant.Jy is refused with both named.
TEST(ConfigScenario, CompensationOverride) {
  const ay::YokeConfig shipped = ay::loadYokeConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/yoke.yaml");
  ASSERT_TRUE(shipped.compensate_yoke);
  const ay::ScenarioConfig fig7 =
      ay::loadScenarioConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/scenarios/fig7_clench_pd.yaml");
  ASSERT_TRUE(fig7.yoke_overrides.compensate_yoke.has_value());
  EXPECT_FALSE(ay::applyOverrides(shipped, fig7.yoke_overrides, "fig7").compensate_yoke);
  const ay::ScenarioConfig fig15 =
      ay::loadScenarioConfig(std::string(ACTIVE_YOKE_SOURCE_DIR) + "/config/scenarios/fig15_pilot_session.yaml");
  EXPECT_TRUE(ay::applyOverrides(shipped, fig15.yoke_overrides, "fig15").compensate_yoke);
  ay::YokeConfig loose = shipped;
  loose.compensate_yoke = false;
  loose.admittance_limits.Ja_min = 0.02;
  ay::YokeOverrides on;
  on.compensate_yoke = true;
  EXPECT_EQ(errorOf([&] { ay::applyOverrides(loose, on, "s.yaml"); }),
            "s.yaml: yoke_overrides.compensate_yoke = true: admittance_limits.Ja_min = 0.02 kg.m^2 of the yoke config "
            "must be > plant.Jy = 0.03 kg.m^2 (with compensation every Ja is the felt inertia)");
}

// ---------------------------------------------------------------- checkAdmittance with limits

TEST(ConfigAdmittanceLimits, PhysicalThenRangeChecks) {
  const ay::AdmittanceLimits lim;
  EXPECT_FALSE(ay::checkAdmittance(ay::AdmittanceParams{1.0, 0.44, 1.0}, lim).has_value());
  EXPECT_EQ(ay::checkAdmittance(ay::AdmittanceParams{std::nan(""), 0.44, 1.0}, lim).value_or(""),
            "Ja = nan: must be a finite number > 0 [kg.m^2]");
  EXPECT_EQ(ay::checkAdmittance(ay::AdmittanceParams{1.0, -0.1, 1.0}, lim).value_or(""),
            "Da = -0.1: must be a finite number >= 0 [N.m.s/rad]");
  EXPECT_EQ(ay::checkAdmittance(ay::AdmittanceParams{0.01, 0.44, 1.0}, lim).value_or(""),
            "Ja = 0.01: must be a finite number in [0.02, 10] [kg.m^2]");
  EXPECT_EQ(ay::checkAdmittance(ay::AdmittanceParams{1.0, 0.44, 250.0}, lim).value_or(""),
            "Ka = 250: must be a finite number in [0, 200] [N.m/rad]");
  // The bounds themselves are allowed.
  EXPECT_FALSE(ay::checkAdmittance(ay::AdmittanceParams{lim.Ja_min, lim.Da_max, lim.Ka_max}, lim).has_value());
}

// ---------------------------------------------------------------- shipped files

TEST(ConfigShipped, YokeYamlHoldsTheIdentifiedPlantOfSection2) {
  const ay::YokeConfig c = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  EXPECT_EQ(c.plant.k, 800.0);
  EXPECT_EQ(c.plant.f, 2.5);
  EXPECT_EQ(c.plant.Jm, 0.16);
  EXPECT_EQ(c.plant.Jy, 0.03);
  EXPECT_EQ(c.plant.gear_ratio, 100.0);
  EXPECT_EQ(c.rate_hz, 1000.0);
  EXPECT_EQ(c.admittance.Ja, 1.0);
  EXPECT_EQ(c.admittance.Da, 0.44);
  EXPECT_EQ(c.admittance.Ka, 1.0);
  // The limits are consistent with each other.
  EXPECT_LT(c.safety.continuous_current, c.safety.peak_current);
  EXPECT_LE(c.torque_limit, c.safety.hard_torque_clamp);
}

TEST(ConfigShipped, PdYamlHoldsThePaperGains) {
  const ay::ControllerConfig c = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  EXPECT_EQ(c.type, ay::ControllerConfig::Type::kPd);
  EXPECT_EQ(c.pd.Kp, 150.0);
  EXPECT_EQ(c.pd.Kv, 4.8);
  EXPECT_EQ(c.pd.tau_v, 0.001);
}

TEST(ConfigShipped, HinfPaperYamlHoldsEquation5AsPrinted) {
  const ay::ControllerConfig c = ay::loadControllerConfig(kRoot + "/config/controllers/hinf_paper.yaml");
  ASSERT_EQ(c.type, ay::ControllerConfig::Type::kStateSpace);
  const ay::StateSpace& s = c.state_space.system;
  EXPECT_FALSE(s.isDiscrete());
  Eigen::Matrix2d A;
  A << -14.85, 388.1, -1.099, -120.8;
  Eigen::Matrix<double, 2, 3> B;
  B << -1854, -29.4, 20.79, 471, 12.31, 2.032;
  Eigen::RowVector2d C(-0.03916, 3.374);
  Eigen::RowVector3d D(0.3516, -0.3053, -0.02547);
  ASSERT_EQ(s.A.rows(), 2);
  ASSERT_EQ(s.A.cols(), 2);
  ASSERT_EQ(s.B.cols(), 3);
  EXPECT_EQ(s.A, Eigen::MatrixXd(A));
  EXPECT_EQ(s.B, Eigen::MatrixXd(B));
  EXPECT_EQ(s.C, Eigen::MatrixXd(C));
  EXPECT_EQ(s.D, Eigen::MatrixXd(D));
  EXPECT_EQ(c.state_space.input_scale, Eigen::Vector3d::Ones());
  EXPECT_EQ(c.state_space.output_scale, 1.0);
}

TEST(ConfigShipped, ScenariosLoadWithTheirPaperSettings) {
  const ay::ScenarioConfig step = ay::loadScenarioConfig(kRoot + "/config/scenarios/free_step.yaml");
  EXPECT_EQ(step.controller.type, ay::ControllerConfig::Type::kPd);
  EXPECT_FALSE(step.pilot.impedance.attached());
  EXPECT_EQ(step.external_torque.at(0.49), 0.0);
  EXPECT_EQ(step.external_torque.at(0.6), 1.0);
  EXPECT_EQ(step.expected_final_theta_y, 1.0 / step.admittance.Ka);

  const ay::ScenarioConfig fig15 = ay::loadScenarioConfig(kRoot + "/config/scenarios/fig15_pilot_session.yaml");
  EXPECT_EQ(fig15.controller.name, "hinf");
  EXPECT_EQ(fig15.admittance.Ja, 0.1);
  EXPECT_EQ(fig15.pilot.impedance.at(4.9).Kp, 5.0);
  EXPECT_EQ(fig15.pilot.impedance.at(5.3).Kp, 100.0);  // clench at 5 s, 0.2 s rise
  EXPECT_EQ(fig15.pilot.impedance.at(5.3).Jp, 0.05);

  const ay::ScenarioConfig fig7 = ay::loadScenarioConfig(kRoot + "/config/scenarios/fig7_clench_pd.yaml");
  EXPECT_EQ(fig7.controller.type, ay::ControllerConfig::Type::kPd);
  EXPECT_EQ(fig7.admittance.Ja, 0.1);
  EXPECT_EQ(fig7.pilot.impedance.at(7.4).Kp, 5.0);
  EXPECT_EQ(fig7.pilot.impedance.at(7.8).Kp, 100.0);  // clench at 7.5 s (Fig. 7)
}

TEST(ConfigShipped, PackageRootFoundFromAScenarioFile) {
  const auto root = ay::findPackageRoot(kRoot + "/config/scenarios/free_step.yaml");
  ASSERT_TRUE(root.has_value());
  EXPECT_TRUE(std::filesystem::equivalent(*root, kRoot));
  EXPECT_FALSE(ay::findPackageRoot("/").has_value());
}

// An install space (make install): the programs in <prefix>/lib/active_yoke, the configs in
// <prefix>/share/active_yoke/config. Seen from a program there, the package root is the share directory.
TEST(ConfigShipped, PackageRootFoundFromAnInstalledProgram) {
  namespace fs = std::filesystem;
  const fs::path prefix = fs::temp_directory_path() / ("ay_install_root_" + std::to_string(::getpid()));
  fs::create_directories(prefix / "share" / "active_yoke" / "config");
  fs::create_directories(prefix / "lib" / "active_yoke");
  fs::copy_file(kRoot + "/config/yoke.yaml", prefix / "share" / "active_yoke" / "config" / "yoke.yaml");
  const auto root = ay::findPackageRoot((prefix / "lib" / "active_yoke" / "yoke_sim").string());
  const auto from_share = ay::findPackageRoot((prefix / "share" / "active_yoke" / "config").string());
  fs::remove_all(prefix);
  ASSERT_TRUE(root.has_value());
  EXPECT_EQ(fs::path(*root), (prefix / "share" / "active_yoke").lexically_normal());
  ASSERT_TRUE(from_share.has_value());
  EXPECT_EQ(fs::path(*from_share), (prefix / "share" / "active_yoke").lexically_normal());
}

// ---------------------------------------------------------------- factories

TEST(ConfigFactories, MakeControllerBuildsThePdOfEquation2) {
  ay::ControllerConfig c;
  c.type = ay::ControllerConfig::Type::kPd;
  c.name = "pd_test";
  c.pd = ay::PdGains{150.0, 4.8, 1e-3};
  auto k = ay::makeController(c, 1e-3);
  ASSERT_NE(dynamic_cast<ay::PdController*>(k.get()), nullptr);
  EXPECT_EQ(k->name(), "pd_test");
  EXPECT_EQ(k->sampleTime(), 1e-3);
  // With theta_m at rest the derivative term is 0: C_m = Kp (theta_ref - theta_y).
  ay::PositionControllerInput in;
  in.tracking_error = 0.01;
  EXPECT_NEAR(k->update(in), 1.5, 1e-12);
}

TEST(ConfigFactories, MakeControllerBuildsTheStateSpaceWithItsDcGain) {
  const ay::ControllerConfig c = ay::loadControllerConfig(kRoot + "/config/controllers/hinf_paper.yaml");
  auto k = ay::makeController(c, 1e-3);
  ASSERT_NE(dynamic_cast<ay::StateSpaceController*>(k.get()), nullptr);
  // Tustin keeps the DC gain: at equilibrium for a constant input the output is (C (-A)^-1 B + D) u.
  const ay::StateSpace& s = c.state_space.system;
  const Eigen::MatrixXd dc = s.C * (-s.A).inverse() * s.B + s.D;
  ay::PositionControllerInput in;
  in.tracking_error = 0.02;
  in.theta_m = 0.1;
  in.torque_measured = 1.5;
  k->seed(in);
  const double expected = dc(0, 0) * 0.02 + dc(0, 1) * 0.1 + dc(0, 2) * 1.5;
  EXPECT_NEAR(k->update(in), expected, 1e-9 * std::abs(expected) + 1e-12);
}

TEST(ConfigFactories, DiscreteControllerAtTheWrongPeriodIsAConfigError) {
  const ay::ControllerConfig c = ay::parseControllerConfig(
      YAML::Load(replaced(kStateSpace, "domain: continuous", "domain: discrete\n  sample_time: 0.002")), "c.yaml");
  EXPECT_EQ(errorOf([&] { ay::makeController(c, 1e-3); }),
            "controller 'state_space': state_space.sample_time = 0.002: must equal the loop period 0.001 [s]");
  EXPECT_EQ(errorOf([&] { ay::makeController(c, 0.0); }),
            "controller 'state_space': sample_time = 0: must be a finite number > 0 [s]");
}

TEST(ConfigFactories, PlantSimAndControlLawConfigsCarryTheYokeValues) {
  ay::YokeConfig y = ay::parseYokeConfig(YAML::Load(kYoke + "command_delay: 2\ntorque_limit: 12\n"), "y.yaml");
  ay::SensorModelSpec sensors;
  sensors.seed = 42;
  const ay::PlantSimConfig p = ay::makePlantSimConfig(y, sensors);
  EXPECT_EQ(p.plant.k, 800.0);
  EXPECT_EQ(p.rate_hz, 1000.0);
  EXPECT_EQ(p.command_delay, 2);
  EXPECT_EQ(p.motor_kt, 0.1);
  EXPECT_EQ(p.sensors.seed, 42u);
  const ay::ControlLawConfig l = ay::makeControlLawConfig(y);
  EXPECT_DOUBLE_EQ(l.sample_time, 1e-3);
  EXPECT_EQ(l.torque_limit, 12.0);
  EXPECT_EQ(l.fade_in_time, y.fade_in_time);
  EXPECT_EQ(l.smoothing_time, y.smoothing_time);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
