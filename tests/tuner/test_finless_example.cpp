// The finless example (data/airframes/finless_F39T.toml, its tuned header
// data/examples/finless_F39T_gains.h): the control-authority sum of docs/EXAMPLES.md
// from the simulator's own flight conditions, and the flights that show what it means.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tvc/core/dryden.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/rng.hpp"
#include "tvc/core/wind.hpp"
#include "tvc/tuner/campaign/margins.hpp"
#include "tvc/tuner/campaign/montecarlo.hpp"
#include "tvc/tuner/formats/airframe_header.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/gains.hpp"
#include "tvc/tuner/formats/gains_header.hpp"

namespace tvc::tuner {
namespace {

Airframe FinlessAirframe() { return LoadAirframe(TVC_DATA_DIR "/airframes/finless_F39T.toml"); }
Scenario DefaultScenario() { return LoadScenario(TVC_DATA_DIR "/scenarios/default.toml"); }
fw::Config ReferenceGainsOn(const Airframe& a) {
  return ConfigForAirframe(a, GainsFromHeader(ReadGainsHeader(ReferenceGainsHeaderPath())));
}
fw::Config ExampleHeader() {
  return ConfigFromHeader(ReadGainsHeader(TVC_DATA_DIR "/examples/finless_F39T_gains.h"));
}

// The largest value a scenario draw takes in magnitude: the end of a uniform range, three sigma
// of a normal one (0.27 % of draws beyond it).
double Largest(const Spread& s) {
  switch (s.kind) {
    case Spread::Kind::kUniform:
      return std::max(std::abs(s.lo), std::abs(s.hi));
    case Spread::Kind::kNormal:
      return 3.0 * s.sigma;
    case Spread::Kind::kNone:
      break;
  }
  return 0.0;
}

// Can the +-5 deg gimbal hold the airframe at the angle of attack the scenario's worst wind makes?
// At a condition (nominal flight, vertical, speed V at height h): the aerodynamic overturning
// moment per radian is I' |K_a| = N_a d (d = x_cg - x_cp), the gimbal's I' B = T l per radian.
// The wind: the scenario's largest steady speed at h (its shear law, WindField) plus 3 sigma of
// the horizontal Dryden gust there at the largest turbulence scale; its angle is
// alpha_w = atan(w / V), not reduced by the rocket's drift with the wind, because the normal force
// would take m V / N_a (checked below to be longer than the whole burn) to carry the rocket along.
// Trim the gimbal must also hold: 3 sigma of the thrust misalignment and of the gimbal's zero
// offset, and 3 sigma of the thrust line's offset over the arm. The CG 3 sigma aft (longer d,
// shorter l). The rocket is held while the moment left after the trim exceeds the wind's:
//   B' (sin d_max - sin d_trim) > |K_a'| sin alpha_w,
// i.e. the authority factor B' sin d_max / (|K_a'| sin alpha_w) exceeds
// 1 / (1 - sin d_trim / sin d_max). Every input is taken at its worst at once.
struct Authority {
  double altitude_m, wind_mps, alpha_w_rad, trim_rad, factor, required, hold_rad;
};

Authority AuthorityAt(const FlightCondition& c, double altitude_m, const Airframe& a,
                      const Scenario& s) {
  WindDraw draw;
  draw.speed_mps = Largest(s.wind.speed_mps);
  draw.reference_height_m = s.wind.reference_height_m;
  draw.shear_exponent = s.wind.shear_exponent;
  const WindField field(draw, Rng(1, 0));
  const double steady = field.SteadySpeed(altitude_m);
  const double w20 = field.SteadySpeed(WindField::kW20Height);
  const double sigma_u = DrydenScales(altitude_m, w20).sigma_u;  // horizontal, along the wind
  const double gust = s.wind.turbulence ? 3.0 * Largest(s.wind.turbulence_scale) * sigma_u : 0.0;
  Authority r{};
  r.altitude_m = altitude_m;
  r.wind_mps = steady + gust;
  r.alpha_w_rad = std::atan(r.wind_mps / c.speed_mps);
  const double d = -c.aero_stiffness_per_s2 * c.inertia_kgm2 / c.normal_force_per_rad;
  const double shift = Largest(s.airframe.cg_m);
  const double k = -c.aero_stiffness_per_s2 * (d + shift) / d;  // |K_a'|
  const double arm = c.moment_arm_m - shift;
  const double b = c.control_per_s2 * arm / c.moment_arm_m;  // B'
  r.trim_rad =
      (Largest(s.thrust.misalignment_deg) + Largest(s.gimbal.zero_offset_deg)) * kDegToRad +
      Largest(s.thrust.offset_m) / arm;
  const double max_sin = std::sin(a.gimbal.max_angle_deg * kDegToRad);
  r.factor = b * max_sin / (k * std::sin(r.alpha_w_rad));
  r.required = 1.0 / (1.0 - std::sin(r.trim_rad) / max_sin);
  r.hold_rad = std::asin(k * std::sin(r.alpha_w_rad) / b);  // nozzle angle that holds the wind
  return r;
}

TEST(FinlessExample, GimbalHoldsTheWorstWindsAngleOfAttackAtMaxQAndBurnout) {
  const Airframe a = FinlessAirframe();
  const Scenario s = DefaultScenario();
  for (const FinParams& f : a.fin_sets) ASSERT_EQ(f.count, 0);
  const std::vector<FlightCondition> along = NominalConditions(a, ReferenceGainsOn(a));
  ASSERT_GT(along.size(), 10u);
  // Height of each tick: the nominal flight is vertical, so the rail's length plus the integral
  // of the speed from rail exit.
  std::vector<double> height(along.size(), a.rail.length_m);
  for (size_t i = 1; i < along.size(); ++i) {
    height[i] = height[i - 1] + 0.5 * (along[i].speed_mps + along[i - 1].speed_mps) *
                                    (along[i].t_s - along[i - 1].t_s);
  }
  const double burn_s = along.back().t_s - along.front().t_s;
  double efolds = 0.0;  // growth of the passive airframe's divergence, integral of sqrt(|K_a|)
  for (size_t i = 1; i < along.size(); ++i) {
    efolds += 0.5 *
              (std::sqrt(std::max(0.0, -along[i].aero_stiffness_per_s2)) +
               std::sqrt(std::max(0.0, -along[i - 1].aero_stiffness_per_s2))) *
              (along[i].t_s - along[i - 1].t_s);
  }
  std::printf("rail exit to burnout %.2f s: passive divergence e^%.2f\n", burn_s, efolds);
  for (const FlightCondition& c : KeyConditions(along)) {
    SCOPED_TRACE(c.name);
    size_t i = 0;
    while (i + 1 < along.size() && along[i].t_s < c.t_s - 1e-9) ++i;
    const Authority r = AuthorityAt(c, height[i], a, s);
    std::printf(
        "%-9s t %.2f s V %.1f m/s h %.1f m: K_a %.2f /s^2, B %.1f /s^2, wind %.2f m/s, "
        "alpha_w %.1f deg, trim %.2f deg, hold %.2f deg; factor %.2f (needs %.2f)\n",
        c.name.c_str(), c.t_s, c.speed_mps, r.altitude_m, c.aero_stiffness_per_s2, c.control_per_s2,
        r.wind_mps, r.alpha_w_rad / kDegToRad, r.trim_rad / kDegToRad, r.hold_rad / kDegToRad,
        r.factor, r.required);
    EXPECT_LT(c.aero_stiffness_per_s2, 0.0) << "finless: the CP is ahead of the CG";
    EXPECT_GT(r.factor, r.required);
    // The drift premise: the normal force carries the rocket with the wind only slowly.
    if (c.name != "rail_exit") {
      EXPECT_GT(c.mass_kg * c.speed_mps / c.normal_force_per_rad, burn_s);
    }
  }
}

// The static instability without the gimbal, the reference gains and the tuned example header
// with it, on the same 16 flights of the default scenario. The passive airframe diverges at
// sqrt(|K_a|) (1.6 /s at rail exit to 4.7 /s at burnout): over the 0.8 s from rail exit to
// burnout that is e^2.8, about x16 (printed by the test above), on the wind's angle of attack at
// rail exit (up to 30 deg in the worst wind) and the rail's tilt (up to 3 deg). A calm, straight
// draw can stay below the 30 deg loss-of-control line until burnout; most do not. With either
// gains every flight is held.
TEST(FinlessExample, PassiveFlightLosesControlTheReferenceAndTunedGainsDoNot) {
  const Airframe a = FinlessAirframe();
  const Scenario s = DefaultScenario();
  const FlightSet set = MakeFlightSet(s, 1, 0, 16);
  SilOptions o;
  o.stop = StopAt::kApogee;
  o.end_once_judged = true;
  const auto failures = [&](const fw::Config& config) {
    return Evaluate(FlyAll(a, config, set, o, 0));
  };
  fw::Config passive = ReferenceGainsOn(a);
  passive.control_enabled = false;
  const Evaluation off = failures(passive);
  std::printf("control off: %d of %zu flights lose control\n", off.loss_of_control,
              set.draws.size());
  EXPECT_GT(off.loss_of_control, static_cast<int>(set.draws.size()) / 2);
  const Evaluation reference = failures(ReferenceGainsOn(a));
  EXPECT_EQ(reference.failures, 0);
  const fw::Config tuned = ExampleHeader();
  const Evaluation example = failures(tuned);
  EXPECT_EQ(example.failures, 0);
  // The example header keeps the airframe's margin limits (as `tvc-tune margins` computes them).
  EXPECT_TRUE(MarginsAtKeyConditions(a, s, tuned, 0.0).meets(a.margin_limits));
}

}  // namespace
}  // namespace tvc::tuner
