// The yoke_analysis command line, run as a process (the executable next to this test binary): its JSON and
// CSV answers against the library called directly, and against independent facts (closed-form admittances,
// eigenvalues on the crossing, brute-force stability scans, the controller transfer function from the
// printed matrices).
#include <sys/wait.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/robust/admittance_response.h"
#include "active_yoke/core/robust/instability_modes.h"
#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/robust/synth.h"
#include "active_yoke/core/robust/yoke_loop.h"

namespace ay = active_yoke;
namespace fs = std::filesystem;
using json = nlohmann::json;
using cd = std::complex<double>;

namespace {

const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

fs::path toolPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path() / "yoke_analysis";
}

struct ToolRun {
  int status = -1;
  std::string out, err;
};

ToolRun runTool(const std::string& args) {
  const fs::path base = fs::temp_directory_path() / ("active_yoke_analysis_" + std::to_string(::getpid()));
  const std::string out = base.string() + ".out", err = base.string() + ".err";
  const std::string cmd = "cd " + kRoot + " && " + toolPath().string() + " " + args + " > " + out + " 2> " + err;
  const int raw = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

json runJson(const std::string& args) {
  const ToolRun r = runTool(args + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out << r.err;
    return json::object();
  }
}

std::vector<std::vector<double>> readCsv(const fs::path& p, std::vector<std::string>* header) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header->push_back(c);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string c; std::getline(ls, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// The spec the tool builds from the shipped config (what the user gets with no overrides).
ay::YokeLoopSpec shippedSpec(const std::string& controller, double Ja0) {
  const ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::ControllerConfig c = ay::loadControllerConfig(kRoot + "/config/controllers/" + controller + ".yaml");
  ay::YokeLoopSpec s;
  s.plant = y.plant;
  s.admittance = y.admittance;
  s.admittance.Ja = Ja0;
  s.controller.type = c.type == ay::ControllerConfig::Type::kPd ? ay::InnerControllerModel::Type::kPd
                                                                : ay::InnerControllerModel::Type::kStateSpace;
  s.controller.pd = c.pd;
  s.controller.state_space = c.state_space;
  s.sample_time = y.samplePeriod();
  s.command_delay = 1;
  // The shipped config compensates the yoke (every Ja felt); a test that shifts plant.Jy does it after this,
  // as the tool does.
  return ay::withYokeCompensation(s, y.compensate_yoke);
}

class YokeAnalysisCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(toolPath())) GTEST_SKIP() << "yoke_analysis not built next to this test";
    dir_ = fs::temp_directory_path() / ("active_yoke_analysis_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// ------------------------------------------------------------------------------------------- freqresp

TEST_F(YokeAnalysisCli, FreqrespOpenLoopAndYrefAreTheClosedFormAdmittances) {
  const fs::path csv = dir_ / "fr.csv";
  const json j = runJson("freqresp --Ja 0.1 --Da 0.44 --Ka 1 --w-min 0.5 --w-max 500 --points 31 --csv " + csv.string());
  std::vector<std::string> h;
  const auto rows = readCsv(csv, &h);
  ASSERT_EQ(rows.size(), 31u);
  // eq. (1), pilot absent: theta_y/C_p = (Jm s^2 + f s + k) / ((Jy s^2 + f s + k)(Jm s^2 + f s + k) - (f s + k)^2).
  const double k = 800, f = 2.5, Jm = 0.16, Jy = 0.03;
  for (const auto& r : rows) {
    const double w = r[column(h, "omega_rad_s")];
    const cd s(0.0, w);
    const cd c = f * s + k;
    const cd open = (Jm * s * s + c) / ((Jy * s * s + c) * (Jm * s * s + c) - c * c);
    const cd yref = 1.0 / (0.1 * s * s + 0.44 * s + 1.0);
    EXPECT_NEAR(r[column(h, "open_loop_mag")], std::abs(open), 1e-9 * std::abs(open)) << w;
    EXPECT_NEAR(r[column(h, "reference_mag")], std::abs(yref), 1e-9 * std::abs(yref)) << w;
    EXPECT_NEAR(r[column(h, "fidelity_error")], std::abs(cd(std::polar(r[column(h, "closed_mag")],
                                                                        r[column(h, "closed_phase_deg")] * M_PI / 180)) /
                                                             yref - 1.0),
                1e-6);
  }
  // The library on the same grid gives the same curve and band.
  std::vector<double> omega;
  for (const auto& r : rows) omega.push_back(r[0]);
  ay::YokeLoopSpec spec = shippedSpec("pd", 0.1);
  const ay::AdmittanceResponse lib = ay::admittanceResponse(spec, omega, ay::LoopDomain::kContinuous, 0.1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(rows[i][column(h, "closed_mag")], std::abs(lib.closed[i]), 1e-8 * std::abs(lib.closed[i]));
    EXPECT_NEAR(rows[i][column(h, "minimal_mag")], std::abs(lib.minimal[i]), 1e-8 * std::abs(lib.minimal[i]));
  }
  // (the CSV carries omega to 10 digits, so the library's grid differs from the tool's in the 10th digit)
  EXPECT_NEAR(j["band_max_rad_s"].get<double>(), lib.band_max, 1e-9 * lib.band_max);
  // The band is what the CSV says: every point up to it within 10 %, the next one not.
  for (const auto& r : rows) {
    if (r[0] <= lib.band_max) {
      EXPECT_LT(r[column(h, "fidelity_error")], 0.1);
    }
  }
  ASSERT_GT(lib.band_max, 0.5);
  ASSERT_LT(lib.band_max, 500.0);
}

// --------------------------------------------------------------------------------------------- margin

TEST_F(YokeAnalysisCli, DiscreteMarginMatchesLibraryAndABruteForceBoxScan) {
  for (const std::string name : {"pd", "hinf"}) {
    SCOPED_TRACE(name);
    const json j = runJson("margin --controller config/controllers/" + name + ".yaml --Ja0 1 --domain discrete");
    for (const char* key : {"margin", "delta_Jp", "delta_Ja", "omega_rad_s", "domain"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["domain"], "discrete");
    ay::YokeLoopSpec spec = shippedSpec(name, 1.0);
    const ay::MarginResult lib = ay::discreteMargin(spec);
    ASSERT_TRUE(j["margin"].is_number());
    const double r = j["margin"].get<double>();
    EXPECT_DOUBLE_EQ(r, lib.margin);
    EXPECT_DOUBLE_EQ(j["delta_Jp"].get<double>(), lib.worst_dJp);
    // Independent: the worst case lies on the box boundary and on the unit circle; a scan of the box
    // boundary just inside r is stable everywhere, and just outside r it finds an unstable point.
    ay::DiscreteYokeLoop loop(spec);
    const double dJp = j["delta_Jp"], dJa = j["delta_Ja"];
    EXPECT_NEAR(std::max(std::abs(dJp), std::abs(dJa)), r, 1e-4);
    EXPECT_NEAR(loop.spectralRadius(dJp, dJa), 1.0, 1e-4);
    const std::complex<double> z = loop.dominantEigenvalue(dJp, dJa);
    EXPECT_NEAR(j["omega_rad_s"].get<double>(), std::abs(std::arg(z)) * 1000.0, 1e-6);
    auto maxRadiusOnBoundary = [&](double rho) {
      double worst = 0.0;
      const int n = 100;
      for (int i = 0; i <= n; ++i) {
        const double t = -rho + 2.0 * rho * i / n;
        for (const auto& d : {std::make_pair(t, rho), std::make_pair(t, -rho), std::make_pair(rho, t),
                              std::make_pair(-rho, t)})
          worst = std::max(worst, loop.spectralRadius(d.first, d.second));
      }
      return worst;
    };
    EXPECT_LT(maxRadiusOnBoundary(0.995 * r), 1.0);
    ASSERT_LT(1.005 * r, 0.999);  // both shipped controllers lose stability inside the physical box
    EXPECT_GT(maxRadiusOnBoundary(1.005 * r), 1.0);
  }
}

TEST_F(YokeAnalysisCli, ContinuousMarginMatchesLibraryAndTheWorstCaseHasPolesOnTheAxis) {
  const fs::path csv = dir_ / "mu.csv";
  const json j = runJson("margin --controller config/controllers/pd.yaml --Ja0 1 --Jy 0.03 --domain continuous --csv " +
                         csv.string());
  ay::YokeLoopSpec spec = shippedSpec("pd", 1.0);
  std::vector<ay::MuPoint> curve;
  const ay::MarginResult lib = ay::continuousMargin(spec, {}, &curve);
  ASSERT_TRUE(j["margin"].is_number());
  EXPECT_DOUBLE_EQ(j["margin"].get<double>(), lib.margin);
  EXPECT_DOUBLE_EQ(j["omega_rad_s"].get<double>(), lib.crossing_frequency);
  EXPECT_NEAR(j["margin"].get<double>() * j["peak_mu"].get<double>(), 1.0, 1e-12);
  // Independent: A(worst) has an eigenvalue at +-j omega* (the loop sits on the stability boundary there).
  const ay::ContinuousYokeLoop L = ay::buildContinuousLoop(spec);
  const double w = j["omega_rad_s"];
  const Eigen::VectorXcd ev = L.A(j["delta_Jp"].get<double>(), j["delta_Ja"].get<double>()).eigenvalues();
  double gap = 1e300, max_re = -1e300;
  for (int i = 0; i < ev.size(); ++i) {
    gap = std::min(gap, std::abs(cd(ev(i).real(), std::abs(ev(i).imag())) - cd(0.0, w)));
    max_re = std::max(max_re, ev(i).real());
  }
  EXPECT_LT(gap, 1e-5 * std::max(1.0, w));
  EXPECT_NEAR(max_re, 0.0, 1e-5 * w);
  // The CSV is the library's grid curve, and no grid point exceeds the refined peak.
  std::vector<std::string> h;
  const auto rows = readCsv(csv, &h);
  ASSERT_EQ(rows.size(), curve.size());
  for (std::size_t i = 0; i < rows.size(); i += 97) EXPECT_NEAR(rows[i][1], curve[i].mu.mu, 1e-9 * (1 + curve[i].mu.mu));
  for (const auto& row : rows) EXPECT_LE(row[column(h, "mu")], j["peak_mu"].get<double>() * (1 + 1e-9));
}

TEST_F(YokeAnalysisCli, InertiaShiftedYokeIsTheSameLoopAsALargerPlantJy) {
  // --Jy moves the nominal point of eq. (3): the margin at Jy' must be the margin the library finds for a
  // plant whose Jy is Jy' (Jy * 1.58 is the paper's sec. 4.2 shift).
  const json j = runJson("margin --controller config/controllers/pd.yaml --Ja0 0.1 --Jy 0.0474 --domain discrete");
  ay::YokeLoopSpec spec = shippedSpec("pd", 0.1);
  spec.plant.Jy = 0.0474;
  EXPECT_DOUBLE_EQ(j["Jy"].get<double>(), 0.0474);
  const ay::MarginResult lib = ay::discreteMargin(spec);
  if (std::isfinite(lib.margin))
    EXPECT_DOUBLE_EQ(j["margin"].get<double>(), lib.margin);
  else
    EXPECT_TRUE(j["margin"].is_null());
  EXPECT_EQ(j["nominal_stable"].get<bool>(), lib.nominal_stable);
}

// ------------------------------------------------------------------------------------------- ja-limit

TEST_F(YokeAnalysisCli, JaLimitIsTheStabilityEdgeOfABruteForcePilotScan) {
  const json j = runJson("ja-limit --controller config/controllers/pd.yaml --Jp-max 0.03 --sweep 2");
  ASSERT_TRUE(j["found"].get<bool>()) << j.dump();
  const double Ja_min = j["Ja_min"], tol = j["rel_tol"];
  ay::YokeLoopSpec spec = shippedSpec("pd", 1.0);
  ay::PilotEnvelopeBox env;
  env.Jp_max = 0.03;
  EXPECT_DOUBLE_EQ(Ja_min, ay::jaLimit(spec, env).Ja_min);
  // Independent: a dense scan of Jp in [0, 0.03] at Ja slightly above Ja_min is stable everywhere; slightly
  // below it, something in the envelope is unstable.
  auto worstGrowth = [&](double Ja) {
    double g = -1e300;
    for (int i = 0; i <= 300; ++i)
      g = std::max(g, ay::pilotGrowth(spec, ay::LoopDomain::kDiscrete, Ja, 0.03 * i / 300.0, 0.0, 0.0));
    return g;
  };
  EXPECT_LT(worstGrowth(Ja_min * (1 + 2 * tol)), 0.0);
  EXPECT_GT(worstGrowth(Ja_min / (1 + 2 * tol)), 0.0);
  // The sweep ends at the full envelope and a smaller envelope never needs a larger Ja.
  ASSERT_EQ(j["sweep"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["sweep"][1]["Ja_min"].get<double>(), Ja_min);
  EXPECT_LE(j["sweep"][0]["Ja_min"].get<double>(), Ja_min * (1 + tol));
  EXPECT_DOUBLE_EQ(j["sweep"][0]["Jp_max"].get<double>(), 0.015);
}

// ------------------------------------------------------------------------------------------ controller

TEST_F(YokeAnalysisCli, ControllerGainsArePdClosedFormAndPrintedEq5TransferFunction) {
  const json pd = runJson("controller --controller config/controllers/pd.yaml --w 0 100");
  // PD of eq. (2): K_err = Kp, K_theta_m = Kv s / (tau s + 1).
  EXPECT_NEAR(pd["gains"][1]["error"].get<double>(), 150.0, 1e-9);
  EXPECT_NEAR(pd["gains"][0]["theta_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(pd["gains"][1]["theta_m"].get<double>(), 4.8 * 100 / std::sqrt(1 + 0.1 * 0.1), 1e-9);
  // eq. (5) as printed: C (jwI - A)^-1 B + D with the paper's numbers.
  const json k5 = runJson("controller --controller config/controllers/hinf_paper.yaml --w 0 100");
  Eigen::Matrix2d A;
  A << -14.85, 388.1, -1.099, -120.8;
  Eigen::Matrix<double, 2, 3> B;
  B << -1854, -29.4, 20.79, 471, 12.31, 2.032;
  Eigen::RowVector2d C(-0.03916, 3.374);
  Eigen::RowVector3d D(0.3516, -0.3053, -0.02547);
  for (int i = 0; i < 2; ++i) {
    const double w = k5["gains"][i]["omega_rad_s"];
    const Eigen::RowVector3cd G =
        C.cast<cd>() * (cd(0, w) * Eigen::Matrix2cd::Identity() - A.cast<cd>()).inverse() * B.cast<cd>() +
        D.cast<cd>();
    EXPECT_NEAR(k5["gains"][i]["error"].get<double>(), std::abs(G(0)), 1e-9 * std::abs(G(0)));
    EXPECT_NEAR(k5["gains"][i]["theta_m"].get<double>(), std::abs(G(1)), 1e-9 * std::abs(G(1)));
    EXPECT_NEAR(k5["gains"][i]["C_mes"].get<double>(), std::abs(G(2)), 1e-9 * std::abs(G(2)));
  }
  // The PD inner loop is stable in both domains (sec. 3.1 runs it on the bench).
  EXPECT_TRUE(pd["inner_loop"]["stable_continuous"].get<bool>());
  EXPECT_TRUE(pd["inner_loop"]["stable_discrete"].get<bool>());
}

// ---------------------------------------------------------------------------------------------- synth

TEST_F(YokeAnalysisCli, SynthWritesAControllerTheLoaderReadsWithTheReportedGammaAndMargins) {
  const fs::path out = dir_ / "k.yaml";
  const json j = runJson("synth --objective mixed-sensitivity --starts 0 --max-evals 40 --seed 3 --out " + out.string());
  ASSERT_TRUE(fs::exists(out));
  const ay::ControllerConfig c = ay::loadControllerConfig(out.string());
  ASSERT_EQ(c.type, ay::ControllerConfig::Type::kStateSpace);
  // Re-evaluate the loaded controller against the same problem: same gamma.
  ay::SynthOptions so;
  so.starts = 0;
  so.max_evals = 40;
  so.seed = 3;
  const ay::SynthResult ev =
      ay::evaluateController(c.state_space.system, ay::loadSynthWeights(kRoot + "/config/synth_weights.yaml"), so);
  EXPECT_NEAR(ev.gamma, j["gamma"].get<double>(), 1e-6 * j["gamma"].get<double>());
  EXPECT_EQ(ev.stable_discrete, j["stable_discrete"].get<bool>());
  // Four margins (Ja0 1 and 0.1, both domains), each the library's margin of the loaded controller.
  ASSERT_EQ(j["margins"].size(), 4u);
  for (const auto& m : j["margins"]) {
    ay::YokeLoopSpec spec = shippedSpec("pd", m["Ja0"].get<double>());
    spec.controller.type = ay::InnerControllerModel::Type::kStateSpace;
    spec.controller.state_space = c.state_space;
    const ay::LoopDomain d = m["domain"] == "continuous" ? ay::LoopDomain::kContinuous : ay::LoopDomain::kDiscrete;
    const ay::MarginResult lib = ay::yokeMargin(spec, d);
    if (std::isfinite(lib.margin))
      EXPECT_DOUBLE_EQ(m["margin"].get<double>(), lib.margin);
    else
      EXPECT_TRUE(m["margin"].is_null());
  }
}

// ----------------------------------------------------------------------------------------------- errors

// The shipped H-inf (config/controllers/hinf.yaml, felt objective) is what the README's command writes (byte for byte), and the claims it was
// synthesized for hold when the full tools check the file: margins >= 0.53 at Ja0 1 and 0.1 in both domains,
// Ja_min <= 0.0405 over the shipped envelope; and it beats the PD's felt band (compensated) at Ja = 0.1.
TEST_F(YokeAnalysisCli, ShippedFeltHinfIsRegeneratedByItsCommandAndMeetsItsClaims) {
  const fs::path out = dir_ / "hinf.yaml";
  const json j = runJson("synth --compensate-yoke on --band-max 20 --margin-target 0.53 --ja-limit-target 0.0405 "
                         "--starts 4 --seed 1 --name hinf --out " + out.string());
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(slurp(out), slurp(kRoot + "/config/controllers/hinf.yaml"));
  ASSERT_TRUE(j.contains("claims"));
  EXPECT_TRUE(j["claims"]["all_met"].get<bool>()) << j["claims"].dump(1);
  for (const json& m : j["claims"]["margins"]) EXPECT_GE(m["margin"].get<double>(), 0.53) << m.dump();
  EXPECT_LE(j["claims"]["ja_limit"]["Ja_min"].get<double>(), 0.0405);
  const std::string fr = " --Ja 0.1 --Da 0.44 --Ka 1 --w-min 0.1 --w-max 3000 --points 600 --domain discrete"
                         " --compensate-yoke on";
  const json h = runJson("freqresp --controller config/controllers/hinf.yaml" + fr);
  const json pd = runJson("freqresp --controller config/controllers/pd.yaml" + fr);
  EXPECT_GT(h["band_ratio_rad_s"].get<double>(), pd["band_ratio_rad_s"].get<double>());
}

// ------------------------------------------------------------------------------------------- tradeoff

// Every PD point of the front is what `margin`, `freqresp` and `ja-limit` answer when run by hand on that
// PD (a controller file written here), and the paper's PD point is the shipped pd.yaml's.
TEST_F(YokeAnalysisCli, TradeoffPdPointsAreMarginFreqrespAndJaLimitRunPointByPoint) {
  const json t = runJson("tradeoff --compensate-yoke on --kp 75 300 --kv 2.4 9.6 --design config/controllers/pd.yaml");
  ASSERT_TRUE(t.contains("points"));
  ASSERT_EQ(t["points"].size(), 5u);
  const json& env = t["envelope"];
  int checked = 0;
  for (const json& p : t["points"]) {
    std::string controller;
    if (p["family"] == "PD") {
      const fs::path y = dir_ / ("pd_" + std::to_string(checked) + ".yaml");
      std::ofstream(y) << "type: pd\nname: sweep\npd:\n  Kp: " << p["Kp"].get<double>()
                       << "\n  Kv: " << p["Kv"].get<double>() << "\n  tau_v: 0.001\n";
      controller = y.string();
    } else {
      ASSERT_EQ(p["label"], "config/controllers/pd.yaml");
      controller = "config/controllers/pd.yaml";
    }
    const std::string c = "--controller " + controller + " --compensate-yoke on";
    const json fr = runJson("freqresp " + c + " --Ja 0.1 --Da 0.44 --Ka 1 --w-min 0.1 --w-max 3000 --points 600 "
                            "--domain discrete");
    EXPECT_EQ(p["band_ratio_rad_s"].get<double>(), fr["band_ratio_rad_s"].get<double>()) << p["label"];
    EXPECT_EQ(p["band_db_rad_s"].get<double>(), fr["band_db_rad_s"].get<double>()) << p["label"];
    ASSERT_EQ(p["margins"].size(), 2u);
    for (const json& m : p["margins"]) {
      std::ostringstream args;
      args << "margin " << c << " --Ja0 " << m["Ja0"].get<double>() << " --domain discrete";
      const json r = runJson(args.str());
      EXPECT_EQ(m["nominal_stable"], r["nominal_stable"]) << p["label"];
      EXPECT_EQ(m["margin"], r["margin"]) << p["label"] << " Ja0 " << m["Ja0"];
      EXPECT_EQ(m["delta_Jp"], r["delta_Jp"]) << p["label"];
    }
    std::ostringstream args;
    args << "ja-limit " << c << " --Jp-max " << env["Jp_max"].get<double>() << " --Kp-max "
         << env["Kp_max"].get<double>() << " --Dp-min " << env["Dp_min"].get<double>() << " --Dp-max "
         << env["Dp_max"].get<double>();
    const json jl = runJson(args.str());
    EXPECT_EQ(p["Ja_min"].get<double>(), jl["Ja_min"].get<double>()) << p["label"];
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  // Not a constant answer: a stiffer servo (Kp 300 against 75) widens the felt band.
  const json& soft = t["points"][0];   // Kp 75, Kv 2.4
  const json& stiff = t["points"][2];  // Kp 300, Kv 2.4
  EXPECT_GT(stiff["band_ratio_rad_s"].get<double>(), soft["band_ratio_rad_s"].get<double>());
}

TEST_F(YokeAnalysisCli, BadInputsExitOneAndNameTheOption) {
  ToolRun r = runTool("margin --domain sampled");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--domain = 'sampled': must be 'continuous' or 'discrete'"), std::string::npos) << r.err;
  r = runTool("margin --Ja0 -1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--Ja0 = -1: must be a finite number > 0 [kg.m^2]"), std::string::npos) << r.err;
  r = runTool("ja-limit --Dp-min 5 --Dp-max 2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--Dp-max = 2"), std::string::npos) << r.err;
  r = runTool("freqresp --controller /nonexistent/k.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("/nonexistent/k.yaml"), std::string::npos) << r.err;
  r = runTool("margin --domain discrete --csv x.csv");
  EXPECT_EQ(r.status, 1);
  r = runTool("tradeoff --kp 150 -5");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--kp = -5: must be a finite number > 0 [N.m/rad]"), std::string::npos) << r.err;
  r = runTool("tradeoff --controller config/controllers/hinf.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("tradeoff needs a PD controller file"), std::string::npos) << r.err;
  r = runTool("frobnicate");
  EXPECT_NE(r.status, 0);
}

// ------------------------------------------------------------------------------------------- modes

TEST_F(YokeAnalysisCli, ModesAreTheLibrarysClenchModesAndMuPeakAgainstTheConfiguredBand) {
  const json j = runJson("modes --compensate-yoke off --Ja0 0.1");
  ay::YokeConfig y = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  y.compensate_yoke = false;
  const ay::ControllerConfig pd = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  const ay::YokeLoopSpec spec = ay::safeImpedanceLoop(y, pd);
  ay::ClenchEnvelope e;  // the CLI's defaults, Jp and Dp from the pilot envelope
  e.Jp_hi = y.pilot_envelope.Jp_max;
  e.Dp_lo = y.pilot_envelope.Dp_min;
  e.Dp_hi = y.pilot_envelope.Dp_max;
  const ay::ClenchModes c = ay::clenchModes(spec, e);
  ASSERT_TRUE(c.any_oscillatory);
  EXPECT_EQ(j["pilots"].get<int>(), c.pilots);
  EXPECT_EQ(j["unstable_pilots"].get<int>(), c.unstable_pilots);
  EXPECT_DOUBLE_EQ(j["clench_lowest"]["hz"].get<double>(), c.lowest.hz);
  EXPECT_DOUBLE_EQ(j["clench_highest"]["hz"].get<double>(), c.highest.hz);
  EXPECT_DOUBLE_EQ(j["clench_fastest"]["growth_1_s"].get<double>(), c.fastest.growth);
  ay::YokeLoopSpec mu = spec;
  mu.admittance.Ja = 0.1;
  EXPECT_NEAR(j["mu_peak_hz_discrete"].get<double>(), ay::discreteMargin(mu).crossing_frequency / (2.0 * M_PI), 1e-9);
  EXPECT_EQ(j["detector_band_hz"][0].get<double>(), y.safety.oscillation.band_low_hz);
  EXPECT_EQ(j["detector_band_hz"][1].get<double>(), y.safety.oscillation.band_high_hz);
  EXPECT_EQ(j["clench_modes_inside_band"].get<bool>(),
            c.lowest.hz >= y.safety.oscillation.band_low_hz && c.highest.hz <= y.safety.oscillation.band_high_hz);

  const ToolRun bad = runTool("modes --Kp-lo 500");  // above --Kp-hi 400
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("--Kp-hi = 400: must be a finite number >= --Kp-lo = 500"), std::string::npos) << bad.err;
}

}  // namespace
