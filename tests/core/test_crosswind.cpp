// The crosswind case of docs/VALIDATION.md ("Crosswind response"): passive, a steady 5 m/s wind
// toward +x at every height, vertical 2 m rail. The 6-DoF model against an independent integration
// of the same flight written the way RocketPy's Flight.u_dot_generalized writes it: every lifting
// surface sees its own air velocity v + w x r_i (r_i from the CG to its CP), its own angle of
// attack alpha_i = acos(axial / |v_i|) and a normal force q_i A C_N_alpha_i(M) alpha_i along its
// lateral flow; the moment is sum r_i x F_i, so the pitch damping is not a separate term. With the
// 6-DoF model's force laws (C_N proportional to sin(alpha), no Mach dependence, no jet damping) the
// two must agree to the integration error: the moment at the CP plus the damping sum is the
// per-surface form, linearised in w. Then each of RocketPy's differing terms is switched on alone
// to measure what it moves:
//   alpha: C_N = C_N_alpha alpha instead of C_N_alpha sin(alpha) (RocketPy);
//   compressibility: Prandtl-Glauert 1/beta on the nose, Diederich's fin formula with beta;
//   variable mass: jet damping mdot (x_nozzle - x_cg)^2 w against the inertia's own rate
//     dI/dt w, and the Coriolis force 2 mdot w x r_nozzle (RocketPy's T03 and T05 terms).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core_test_util.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/barrowman.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/rigid_body.hpp"
#include "tvc/core/rk4.hpp"
#include "tvc/core/rocket_sim.hpp"

namespace tvc {
namespace {

const Eigen::Vector3d kWind(5.0, 0.0, 0.0);  // m/s, toward +x (from 270 deg)

struct Figures {
  double tilt_2s_deg = 0.0;
  double tilt_burnout_deg = 0.0;
  double x_apogee_m = 0.0;
  double apogee_m = 0.0;
};

struct Terms {
  bool alpha_linear = false;
  bool compressibility = false;
  bool variable_mass = false;
};

// The per-surface integration (state p, v of the CG in W, q_WB, w_B), RK4 at step h.
class PerSurfaceFlight {
 public:
  PerSurfaceFlight(const Airframe& a, const Vehicle& v, Terms terms)
      : v_(v), terms_(terms), b_(Barrowman(a.body, a.nose, a.fin_sets.front())) {
    const FinParams& f = a.fin_sets.front();
    const double area_fin = 0.5 * (f.root_chord_m + f.tip_chord_m) * f.span_m;
    aspect_ = 2.0 * f.span_m * f.span_m / area_fin;
    cos_mid_sweep_ =
        std::cos(std::atan2(f.sweep_m + 0.5 * f.tip_chord_m - 0.5 * f.root_chord_m, f.span_m));
    nozzle_m_ = a.motor.position_m;
  }

  Figures Fly(double h) {
    using S = Eigen::Matrix<double, 13, 1>;
    S x = S::Zero();
    x[6] = 1.0;  // identity attitude
    bool on_rail = true;
    Figures out;
    bool have_2s = false, have_bo = false;
    const double t_bo = v_.ignition_time_s + v_.burn_time;
    for (long i = 0;; ++i) {
      const double t = static_cast<double>(i) * h;
      auto f = [&](double ts, const S& y) { return Rate(ts, y, on_rail); };
      x = Rk4Step(f, t, x, h);
      const double t1 = static_cast<double>(i + 1) * h;
      if (on_rail) {
        if (x[2] <= 0.0 && x[5] <= 0.0) x.segment<6>(0).setZero();  // held on the pad
        if (x[2] >= v_.rail_length) on_rail = false;
      }
      const Eigen::Quaterniond q = Eigen::Quaterniond(x[6], x[7], x[8], x[9]).normalized();
      x[6] = q.w(), x[7] = q.x(), x[8] = q.y(), x[9] = q.z();
      const double tilt = TiltAngle(q) * 180.0 / kPi;
      if (!have_2s && t1 >= 2.0 - 1e-9) out.tilt_2s_deg = tilt, have_2s = true;
      if (!have_bo && t1 >= t_bo - 1e-9) out.tilt_burnout_deg = tilt, have_bo = true;
      if (t1 > 1.0 && x[5] <= 0.0) {
        out.x_apogee_m = x[0];
        out.apogee_m = x[2];
        return out;
      }
    }
  }

 private:
  Eigen::Matrix<double, 13, 1> Rate(double t, const Eigen::Matrix<double, 13, 1>& x,
                                    bool on_rail) const {
    const double t_motor = t - v_.ignition_time_s;
    std::size_t hint = 0;
    const double thrust = v_.curve.Thrust(t_motor, hint);
    const MassProperties mp =
        v_.mass.Properties(v_.curve.Impulse(t_motor, hint), v_.exhaust_velocity);
    const Eigen::Vector3d p = x.segment<3>(0), vel = x.segment<3>(3);
    const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
    const Eigen::Matrix3d r_wb = q.toRotationMatrix();
    const Eigen::Vector3d w = x.segment<3>(10);
    const double rho = AirDensity(p.z());
    const double area = v_.reference_area;
    const Eigen::Vector3d v_air_b = r_wb.transpose() * (vel - kWind);
    const double speed = v_air_b.norm();
    const double mach = speed / SpeedOfSound(p.z());
    // Axial drag on the full air speed, against the axial flow.
    Eigen::Vector3d f_b(0.0, 0.0,
                        (v_air_b.z() >= 0 ? -1.0 : 1.0) * 0.5 * rho * speed * speed * v_.cd * area);
    f_b.z() += thrust;
    Eigen::Vector3d m_b = Eigen::Vector3d::Zero();
    const double beta = std::sqrt(1.0 - std::min(mach, 0.8) * std::min(mach, 0.8));
    for (int s = 0; s < 2; ++s) {
      const AeroComponent& c = s == 0 ? b_.nose : b_.fins;
      double cna = c.cn_alpha;
      if (terms_.compressibility) {
        if (s == 0) {
          cna /= beta;
        } else {
          const double fd0 = aspect_ / cos_mid_sweep_, fd = fd0 * beta;
          cna *= (2.0 + std::sqrt(fd0 * fd0 + 4.0)) / (2.0 + std::sqrt(fd * fd + 4.0));
        }
      }
      const Eigen::Vector3d r(0.0, 0.0, mp.cg_m - c.cp_m);
      const Eigen::Vector3d u = v_air_b + w.cross(r);  // air-relative velocity of the surface
      const double us = u.norm();
      const double lat = u.head<2>().norm();
      if (lat <= 0.0) continue;
      const double alpha = std::atan2(lat, u.z());
      const double coeff = cna * (terms_.alpha_linear ? alpha : std::sin(alpha));
      const double n = 0.5 * rho * us * us * area * coeff;
      const Eigen::Vector3d fn(-n * u.x() / lat, -n * u.y() / lat, 0.0);
      f_b += fn;
      m_b += r.cross(fn);
    }
    // Pitch damping beyond the surfaces' own (the airframe's extra C_mq; zero by default).
    const double d = v_.reference_diameter;
    m_b.head<2>() += 0.25 * rho * speed * area * d * d * v_.extra_cmq * w.head<2>();
    const Eigen::Vector3d g(0.0, 0.0, -kG0);
    Eigen::Matrix<double, 13, 1> dx = Eigen::Matrix<double, 13, 1>::Zero();
    dx.segment<3>(0) = vel;
    if (on_rail) {
      const double a = (r_wb * f_b).z() / mp.mass + g.z();
      const bool held = p.z() <= 0.0 && vel.z() <= 0.0 && a < 0.0;
      dx[5] = held ? 0.0 : a;
      return dx;
    }
    const double mdot =
        thrust > 0.0 && t_motor < v_.burn_time ? -thrust / v_.exhaust_velocity : 0.0;
    if (terms_.variable_mass && mdot < 0.0) {
      // dI/dt from the mass model (the propellant's share falls with its mass), and the nozzle's
      // jet: I w' = M - (dI/dt - mdot r_n^2) w, plus the Coriolis force of the exhaust.
      const double dt = 1e-4;
      std::size_t hh = 0;
      const MassProperties later =
          v_.mass.Properties(v_.curve.Impulse(t_motor + dt, hh), v_.exhaust_velocity);
      const double i_dot = (later.inertia_transverse - mp.inertia_transverse) / dt;
      const double r_n = nozzle_m_ - mp.cg_m;
      m_b.head<2>() -= (i_dot - mdot * r_n * r_n) * w.head<2>();
      const Eigen::Vector3d r_noz(0.0, 0.0, -r_n);
      f_b += w.cross(2.0 * mdot * r_noz);
    }
    dx.segment<3>(3) = r_wb * f_b / mp.mass + g;
    dx.segment<4>(6) = QuaternionRate<double>(x.segment<4>(6), w);
    const Eigen::Vector3d inertia(mp.inertia_transverse, mp.inertia_transverse, mp.inertia_axial);
    dx.segment<3>(10) = (m_b - w.cross(inertia.cwiseProduct(w))).cwiseQuotient(inertia);
    return dx;
  }

  const Vehicle& v_;
  Terms terms_;
  BarrowmanResult b_;
  double aspect_ = 0.0, cos_mid_sweep_ = 1.0, nozzle_m_ = 0.0;
};

Figures FlyRocketSim(const Vehicle& v, double h) {
  RocketSim sim(v, h);
  SimInputs in;
  in.wind_W = kWind;
  Figures out;
  bool have_2s = false, have_bo = false;
  const double t_bo = v.ignition_time_s + v.burn_time;
  while (sim.events().apogee_time < 0.0) {
    sim.Step(in);
    const double tilt = sim.tilt() * 180.0 / kPi;
    if (!have_2s && sim.time() >= 2.0 - 1e-9) out.tilt_2s_deg = tilt, have_2s = true;
    if (!have_bo && sim.time() >= t_bo - 1e-9) out.tilt_burnout_deg = tilt, have_bo = true;
  }
  out.x_apogee_m = sim.p_W().x();
  out.apogee_m = sim.events().apogee_m;
  return out;
}

void Print(const char* name, const Figures& f) {
  std::printf("%-34s tilt 2 s %6.3f deg, burnout %6.3f deg, x at apogee %8.2f m, apogee %7.2f m\n",
              name, f.tilt_2s_deg, f.tilt_burnout_deg, f.x_apogee_m, f.apogee_m);
}

TEST(Crosswind, PerSurfaceFormAgreesAndRocketPysTermsMoveLittle) {
  const Airframe a = test::DefaultAirframe();
  const Vehicle v = BuildVehicle(a);
  constexpr double kStep = 0.001;
  const Figures sim = FlyRocketSim(v, kStep);
  Print("6-DoF model", sim);
  const Figures same = PerSurfaceFlight(a, v, {}).Fly(kStep);
  Print("per surface, the same force laws", same);
  // Linearised in w the forms are identical; what is left is second order in the surfaces' w r
  // / V (at most ~1e-3 here) and the rail exit found to a step.
  EXPECT_NEAR(same.tilt_2s_deg, sim.tilt_2s_deg, 5e-3 * sim.tilt_2s_deg);
  EXPECT_NEAR(same.tilt_burnout_deg, sim.tilt_burnout_deg, 5e-3 * sim.tilt_burnout_deg);
  EXPECT_NEAR(same.x_apogee_m, sim.x_apogee_m, 5e-3 * std::abs(sim.x_apogee_m));

  const Figures alpha = PerSurfaceFlight(a, v, {true, false, false}).Fly(kStep);
  Print("+ C_N linear in alpha", alpha);
  const Figures comp = PerSurfaceFlight(a, v, {false, true, false}).Fly(kStep);
  Print("+ compressibility (beta)", comp);
  const Figures mass = PerSurfaceFlight(a, v, {false, false, true}).Fly(kStep);
  Print("+ jet damping, dI/dt, Coriolis", mass);
  const Figures all = PerSurfaceFlight(a, v, {true, true, true}).Fly(kStep);
  Print("RocketPy's force laws (all three)", all);
  // Each moves the figures by under 1 %: none is the 11 % (tilt at 2 s) to 23 % (x at apogee)
  // between this model and the published RocketPy figures for the case.
  for (const Figures* f : {&alpha, &comp, &mass, &all}) {
    EXPECT_NEAR(f->tilt_2s_deg, sim.tilt_2s_deg, 0.01 * sim.tilt_2s_deg);
    EXPECT_NEAR(f->tilt_burnout_deg, sim.tilt_burnout_deg, 0.01 * sim.tilt_burnout_deg);
    EXPECT_NEAR(f->x_apogee_m, sim.x_apogee_m, 0.01 * std::abs(sim.x_apogee_m));
  }
}

}  // namespace
}  // namespace tvc

namespace tvc {
namespace {

// What does reproduce RocketPy's published figures for the case (tilt 10.7 deg at 2 s, 20.0 deg
// at burnout, x -327.5 m and apogee 1070.68 m at apogee): the rocket's transverse inertia 0.09
// instead of 0.30 kg m^2 (0.18 instead of 0.39 kg m^2 with the motor at liftoff). Stiffness and
// damping enter the attitude only over the inertia, so the same figures follow from any input
// of that run that made both 2.2 times larger relative to it; the windless flight, which the
// inertia does not touch, agrees either way. Every figure within 3 %.
TEST(Crosswind, RocketPysFiguresFollowFromASmallerInertia) {
  Airframe a = test::DefaultAirframe();
  a.mass.inertia_transverse_kgm2 = 0.09;
  const Vehicle v = BuildVehicle(a);
  const Figures f = FlyRocketSim(v, 0.001);
  Print("6-DoF model, I = 0.09 kg m^2", f);
  EXPECT_NEAR(f.tilt_2s_deg, 10.7, 0.03 * 10.7);
  EXPECT_NEAR(f.tilt_burnout_deg, 20.0, 0.03 * 20.0);
  EXPECT_NEAR(f.x_apogee_m, -327.5, 0.03 * 327.5);
  EXPECT_NEAR(f.apogee_m, 1070.68, 0.03 * 1070.68);
}

}  // namespace
}  // namespace tvc
