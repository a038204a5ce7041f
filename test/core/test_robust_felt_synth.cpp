// synthesizeFelt(): reproducible from its seed, and its result meets what it claims when checked by the full
// tools (box margins in the discrete domain, real mu in the continuous one, jaLimit on the envelope box).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "active_yoke/core/config/config.h"
#include "active_yoke/core/robust/felt_synth.h"
#include "active_yoke/core/robust/ja_limit.h"
#include "active_yoke/core/robust/margin.h"
#include "active_yoke/core/robust/safe_impedance.h"
#include "active_yoke/core/robust/synth.h"

namespace ay = active_yoke;

namespace {
const std::string kRoot = ACTIVE_YOKE_SOURCE_DIR;

ay::YokeLoopSpec compensatedPdLoop() {
  const ay::YokeConfig yoke = ay::loadYokeConfig(kRoot + "/config/yoke.yaml");
  const ay::ControllerConfig pd = ay::loadControllerConfig(kRoot + "/config/controllers/pd.yaml");
  return ay::withYokeCompensation(ay::safeImpedanceLoop(yoke, pd), true);
}

ay::FeltSynthOptions smallProblem() {
  ay::FeltSynthOptions o;
  o.starts = 1;
  o.max_evals = 300;
  o.omega_max = 30.0;
  o.margin_target = 0.4;
  o.envelope = ay::PilotEnvelopeBox{0.06, 0.0, 0.0, 10.0};
  o.ja_limit_target = 0.08;
  return o;
}
}  // namespace

TEST(FeltSynth, SampledConstraintsAgreeWithTheFullToolsOnThePd) {
  // The compensated PD meets a 0.4 margin at Ja0 = 1 and 0.1 (discreteMargin: 0.945 and 0.524) and has
  // Ja_min = 0.084 over the envelope (jaLimit): the sampled constraints must say the same, and the Ja-limit
  // one must flip between targets on either side of that Ja_min.
  const ay::YokeLoopSpec spec = compensatedPdLoop();
  ay::FeltSynthOptions o = smallProblem();
  const ay::StateSpace pd = ay::pdCanonicalController(ay::PdGains{});
  ay::YokeLoopSpec s = spec;
  s.admittance = {1.0, 0.44, 1.0};
  const ay::JaLimitResult jl = ay::jaLimit(s, o.envelope);
  ASSERT_TRUE(jl.found);
  o.ja_limit_target = 0.9 * jl.Ja_min;
  const ay::FeltDesignScore below = ay::scoreFeltDesign(spec, pd, o);
  o.ja_limit_target = 1.1 * jl.Ja_min;
  const ay::FeltDesignScore above = ay::scoreFeltDesign(spec, pd, o);
  std::printf("[felt synth PD] Ja_min %.4g; error %.4g; constraints at 0.9 Ja_min:", jl.Ja_min, below.error);
  for (double g : below.constraints) std::printf(" %.3g", g);
  std::printf("\n");
  ASSERT_EQ(below.constraints.size(), 8u);  // poles, |D| x 3, nominal, box at Ja0 1 and 0.1, envelope
  EXPECT_LE(below.constraints[4], 0.0);
  EXPECT_LE(below.constraints[5], 0.0);
  EXPECT_LE(below.constraints[6], 0.0);
  EXPECT_GT(below.constraints[7], 0.0);
  EXPECT_LE(above.constraints[7], 0.0);
  EXPECT_LE(above.violation, 0.0);
  EXPECT_TRUE(std::isfinite(below.error));
}

TEST(FeltSynth, SameSeedSameControllerAndTheClaimsHoldInBothDomains) {
  const ay::YokeLoopSpec spec = compensatedPdLoop();
  ay::FeltSynthOptions o = smallProblem();
  o.margin_target = 0.5;
  o.ja_limit_target = 0.06;
  o.seed = 7;
  const ay::StateSpace start = ay::pdCanonicalController(ay::PdGains{});
  const ay::FeltSynthResult a = ay::synthesizeFelt(spec, start, o);
  const ay::FeltSynthResult b = ay::synthesizeFelt(spec, start, o);
  std::printf("[felt synth seed 7] feasible %d verified %d error %.4g start %.4g evals %d witnesses %d violation %.3g Ja_min %.4g margins", a.feasible, a.verified, a.error, a.error_start, a.evaluations, a.witnesses, a.constraint_violation, a.ja_limit);
  for (double m : a.discrete_margins) std::printf(" %.4g", m);
  std::printf("\n");
  ASSERT_EQ(a.controller.B.size(), b.controller.B.size());
  EXPECT_EQ(a.controller.A, b.controller.A);
  EXPECT_EQ(a.controller.B, b.controller.B);
  EXPECT_EQ(a.controller.D, b.controller.D);
  EXPECT_EQ(a.error, b.error);
  ASSERT_TRUE(a.feasible);
  ASSERT_TRUE(a.verified);
  EXPECT_LT(a.error, a.error_start);
  std::printf("[felt synth seed 7] error %.4g (PD start %.4g), %d evaluations, %d witnesses, Ja_min %.4g\n", a.error,
              a.error_start, a.evaluations, a.witnesses, a.ja_limit);
  // Independent checks of the claims: the margin at each Ja0 in both domains (real mu with Pade hold/delay, and
  // the exact sampled loop), and the Ja limit over the whole envelope box.
  ay::YokeLoopSpec s = spec;
  s.controller.type = ay::InnerControllerModel::Type::kStateSpace;
  s.controller.state_space.system = a.controller;
  s = ay::withYokeCompensation(s, true);
  for (double Ja0 : o.margin_Ja0) {
    s.admittance = {Ja0, 0.44, 1.0};
    const ay::MarginResult c = ay::continuousMargin(s);
    const ay::MarginResult d = ay::discreteMargin(s);
    std::printf("[felt synth seed 7] Ja0 %.2g: margin continuous %.4g, discrete %.4g (claimed >= %.2g)\n", Ja0,
                c.margin, d.margin, o.margin_target);
    EXPECT_TRUE(c.nominal_stable);
    EXPECT_TRUE(d.nominal_stable);
    EXPECT_GE(c.margin, o.margin_target * (1.0 - 1e-3));  // the Pade model is within 0.1 % of the sampled loop here
    EXPECT_GE(d.margin, o.margin_target);
  }
  s.admittance = {1.0, 0.44, 1.0};
  const ay::JaLimitResult jl = ay::jaLimit(s, o.envelope);
  EXPECT_LE(jl.Ja_min, o.ja_limit_target);
  // The felt error it reports is the one of its controller.
  EXPECT_DOUBLE_EQ(ay::scoreFeltDesign(spec, a.controller, o).error, a.error);
}
