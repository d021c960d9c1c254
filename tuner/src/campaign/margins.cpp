// Stability margins of the discrete attitude loop; the model is described in margins.hpp.
#include "tvc/tuner/campaign/margins.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "tvc/core/math.hpp"
#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/fw/filter.hpp"

namespace tvc::tuner {

namespace {

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * kPi;

// Everything the loop needs at one condition, in the control tick's discrete time.
struct LoopModel {
  double T = 0.01;  // control tick
  // Airframe + actuator over one tick, s = (theta, q, gamma, d, delay line of d for an extra
  // delay), from the held command.
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
  double command_gain = 0.0;  // g_c = I' / (max(T, T_min) max(l, l_min)), times timing.gain
  int refresh_ticks = 1;      // m
  int sensor_ticks = 1;       // latency, whole ticks
  double b0, b1, b2, a1, a2;  // the firmware's biquad
  double kp, ki, kd;
};

LoopModel BuildModel(const fw::Config& config, const FlightCondition& c, const LoopTiming& t) {
  LoopModel m;
  m.T = 1.0 / t.control_rate_hz;
  const int substeps = std::max(1, static_cast<int>(std::lround(m.T / t.step_s)));
  const double h = m.T / substeps;
  // Airframe (theta, q, gamma) with the nozzle angle as input.
  const double v = std::max(c.speed_mps, 1.0);
  const double turn = (c.thrust_n - c.drag_n + c.normal_force_per_rad) / (c.mass_kg * v);
  Eigen::Matrix4d aug = Eigen::Matrix4d::Zero();
  aug(0, 1) = 1.0;
  aug(1, 0) = -c.aero_stiffness_per_s2;
  aug(1, 1) = -c.aero_damping_per_s;
  aug(1, 2) = c.aero_stiffness_per_s2;
  aug(1, 3) = c.control_per_s2;
  aug(2, 0) = turn;
  aug(2, 2) = -turn + kG0 / v;
  aug(2, 3) = -c.thrust_n / (c.mass_kg * v);
  // exp([[A, B], [0, 0]] h) = [[Ad, Bd], [0, 1]]: the airframe over a step with the angle held.
  const Eigen::Matrix4d e = (aug * h).exp();
  const Eigen::Matrix3d Ad = e.topLeftCorner<3, 3>();
  const Eigen::Vector3d Bd = e.topRightCorner<3, 1>();
  const double a = t.time_constant_s > 0.0 ? -std::expm1(-h / t.time_constant_s) : 1.0;
  // One physics step as the SIL takes it: the actuator moves, the airframe then sees the
  // nozzle's mean angle over the step (trapezoidal, (d_old + d_new) / 2), or with an extra delay
  // of n steps the mean of n steps ago.
  const int nd = static_cast<int>(std::lround(std::max(t.extra_delay_s, 0.0) / h));
  const int np = 4 + nd;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(np, np);
  Eigen::VectorXd N = Eigen::VectorXd::Zero(np);
  M(3, 3) = 1.0 - a;  // d' = (1 - a) d + a c
  N(3) = a;
  // The angle the airframe sees, as a row over the state before the step (plus `applied_c` c).
  Eigen::RowVectorXd applied = Eigen::RowVectorXd::Zero(np);
  double applied_c = 0.0;
  if (nd == 0) {
    applied(3) = 1.0 - 0.5 * a;
    applied_c = 0.5 * a;
  } else {
    applied(4 + nd - 1) = 1.0;
    for (int i = nd - 1; i > 0; --i) M(4 + i, 4 + i - 1) = 1.0;
    M(4, 3) = 1.0 - 0.5 * a;
    N(4) = 0.5 * a;
  }
  M.topLeftCorner(3, 3) = Ad;
  M.topRows(3) += Bd * applied;
  N.head(3) += Bd * applied_c;
  m.Phi = Eigen::MatrixXd::Identity(np, np);
  m.Gamma = Eigen::VectorXd::Zero(np);
  for (int i = 0; i < substeps; ++i) {
    m.Gamma = M * m.Gamma + N;
    m.Phi = M * m.Phi;
  }
  const double thrust = std::max(c.thrust_n, static_cast<double>(config.thrust_floor_n));
  const double arm = std::max(c.moment_arm_m, static_cast<double>(config.moment_arm_floor_m));
  m.command_gain = t.gain * c.inertia_kgm2 / (thrust * arm);
  m.refresh_ticks = std::max(1, static_cast<int>(std::lround(t.control_rate_hz / t.update_hz)));
  m.sensor_ticks = std::max(0, t.sensor_latency_ticks);
  const fw::BiquadCoefficients f =
      fw::DesignButterworthLowPass(static_cast<float>(t.control_rate_hz), config.cutoff_hz);
  m.b0 = f.b0;
  m.b1 = f.b1;
  m.b2 = f.b2;
  m.a1 = f.a1;
  m.a2 = f.a2;
  m.kp = config.kp_per_s2;
  m.ki = config.ki_per_s3;
  m.kd = config.kd_per_s;
  return m;
}

Complex Loop(const LoopModel& m, double w) {
  const Complex z = std::polar(1.0, w * m.T);
  const Complex zi = 1.0 / z;
  const int np = static_cast<int>(m.Phi.rows());
  Complex plant;  // command -> sampled rate
  if (np == 4) {  // the usual case, at fixed size
    const Eigen::Matrix4cd zI_Phi =
        z * Eigen::Matrix4cd::Identity() - Eigen::Matrix4d(m.Phi).cast<Complex>();
    plant = zI_Phi.partialPivLu().solve(Eigen::Vector4d(m.Gamma).cast<Complex>())(1);
  } else {
    const Eigen::MatrixXcd zI_Phi = z * Eigen::MatrixXcd::Identity(np, np) - m.Phi.cast<Complex>();
    plant = zI_Phi.partialPivLu().solve(m.Gamma.cast<Complex>())(1);
  }
  Complex refresh = 0.0;
  for (int i = 0; i < m.refresh_ticks; ++i) refresh += std::pow(zi, i);
  refresh /= static_cast<double>(m.refresh_ticks);
  const Complex sensor = std::polar(1.0, -w * m.sensor_ticks * m.T);
  const Complex filter = (m.b0 + m.b1 * zi + m.b2 * zi * zi) / (1.0 + m.a1 * zi + m.a2 * zi * zi);
  const Complex integ = m.T / (1.0 - zi);  // the gyro's rectangular integral
  const Complex pid = (m.kp + m.ki * m.T * zi / (1.0 - zi)) * integ + m.kd;
  return m.command_gain * refresh * plant * sensor * filter * pid;
}

// The closed loop's state and its one-tick update (linear, no constant term), for the
// eigenvalues and the step response.
struct ClosedLoop {
  const LoopModel& m;
  int delay;  // sensor ticks
  int np;     // plant states
  // Layout: plant 0..np-1, delay line (q of the last `delay` ticks), theta_est, biquad e (x1, x2,
  // y1, y2), biquad w (same), integral, refresh line (m - 1 previous commands).
  int size() const { return np + delay + 1 + 4 + 4 + 1 + (m.refresh_ticks - 1); }

  double Biquad(const Eigen::VectorXd& s, Eigen::VectorXd& n, int i, double x) const {
    const double y = m.b0 * x + m.b1 * s(i) + m.b2 * s(i + 1) - m.a1 * s(i + 2) - m.a2 * s(i + 3);
    n(i + 1) = s(i);
    n(i) = x;
    n(i + 3) = s(i + 2);
    n(i + 2) = y;
    return y;
  }

  // Returns the next state; `reference` is the tilt the loop holds.
  Eigen::VectorXd Tick(const Eigen::VectorXd& s, double reference) const {
    Eigen::VectorXd n = Eigen::VectorXd::Zero(size());
    const int line = np;
    const int theta_i = line + delay;
    const int be = theta_i + 1;
    const int bw = be + 4;
    const int integ_i = bw + 4;
    const int refresh_i = integ_i + 1;
    const double q_now = s(1);
    const double w_m = delay == 0 ? q_now : s(line + delay - 1);
    for (int i = delay - 1; i > 0; --i) n(line + i) = s(line + i - 1);
    if (delay > 0) n(line) = q_now;
    const double theta_est = s(theta_i) + m.T * w_m;
    n(theta_i) = theta_est;
    const double ef = Biquad(s, n, be, theta_est - reference);
    const double wf = Biquad(s, n, bw, w_m);
    const double alpha = -(m.kp * ef + m.ki * s(integ_i) + m.kd * wf);
    n(integ_i) = s(integ_i) + ef * m.T;
    const double cmd = m.command_gain * alpha;
    double held = cmd;
    for (int i = 0; i < m.refresh_ticks - 1; ++i) held += s(refresh_i + i);
    held /= static_cast<double>(m.refresh_ticks);
    for (int i = m.refresh_ticks - 2; i > 0; --i) n(refresh_i + i) = s(refresh_i + i - 1);
    if (m.refresh_ticks > 1) n(refresh_i) = cmd;
    n.head(np) = m.Phi * s.head(np) + m.Gamma * held;
    return n;
  }
};

double SpectralRadius(const LoopModel& m) {
  const ClosedLoop cl{m, m.sensor_ticks, static_cast<int>(m.Phi.rows())};
  const int n = cl.size();
  Eigen::MatrixXd A(n, n);
  for (int j = 0; j < n; ++j) A.col(j) = cl.Tick(Eigen::VectorXd::Unit(n, j), 0.0);
  const Eigen::VectorXcd ev = A.eigenvalues();
  // The loop has one eigenvalue at exactly 1 whatever the gains: the gyro-integrated attitude
  // cannot see a constant offset from the true attitude, so every offset is an equilibrium (the
  // integral holds the aerodynamic moment of the resulting angle of attack). It is neutral, not
  // an instability of the loop: the one eigenvalue nearest to 1 is left out, if it is within
  // rounding of 1.
  int neutral = -1;
  double nearest = 1e-7;
  for (int i = 0; i < ev.size(); ++i) {
    const double d = std::abs(ev(i) - Complex(1.0, 0.0));
    if (d < nearest) {
      nearest = d;
      neutral = i;
    }
  }
  double r = 0.0;
  for (int i = 0; i < ev.size(); ++i)
    if (i != neutral) r = std::max(r, std::abs(ev(i)));
  return r;
}

// Bisection of a sign change of f between a and b (f(a) f(b) <= 0).
template <class F>
double Refine(F f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 40 && b - a > 1e-9 * b; ++i) {
    const double mid = 0.5 * (a + b);
    const double fm = f(mid);
    if ((fm <= 0.0) == (fa <= 0.0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

std::vector<FlightCondition> NominalConditions(const Airframe& airframe, const fw::Config& config,
                                               double step_s) {
  const Vehicle vehicle = BuildVehicle(airframe);
  RocketSim sim(vehicle, step_s);
  const double tick = 1.0 / static_cast<double>(config.control_rate_hz);
  const int substeps = std::max(1, static_cast<int>(std::lround(tick / sim.step())));
  const double area = vehicle.reference_area;
  std::vector<FlightCondition> out;
  const double t_end = vehicle.ignition_time_s + vehicle.burn_time;
  while (sim.time() <= t_end && sim.phase() != FlightPhase::kLanded) {
    for (int i = 0; i < substeps; ++i) sim.Step(SimInputs{});
    if (sim.phase() != FlightPhase::kFreeFlight) continue;
    const double thrust = sim.thrust();
    if (thrust < config.burnout_thrust_n) {
      if (!out.empty()) break;  // the end of the controlled ascent
      continue;
    }
    const MassProperties mp = sim.mass_properties();
    FlightCondition c;
    c.t_s = sim.time();
    c.speed_mps = sim.v_W().norm();
    c.altitude_m = sim.p_W().z();
    c.thrust_n = thrust;
    c.dynamic_pressure_pa = sim.dynamic_pressure();
    c.density_kgm3 = 2.0 * c.dynamic_pressure_pa / (c.speed_mps * c.speed_mps);
    c.drag_n = c.dynamic_pressure_pa * vehicle.cd * area;
    c.mass_kg = mp.mass;
    c.cg_m = mp.cg_m;
    c.inertia_kgm2 = mp.inertia_transverse;
    c.normal_force_per_rad = vehicle.cn_alpha * c.dynamic_pressure_pa * area;
    c.aero_stiffness_per_s2 = c.normal_force_per_rad * (vehicle.cp_m - mp.cg_m) / c.inertia_kgm2;
    const double cg = mp.cg_m;
    const double damping = PitchDamping(vehicle, c.density_kgm3, c.speed_mps, cg);
    c.aero_damping_per_s = -damping / c.inertia_kgm2;
    c.moment_arm_m = vehicle.pivot_m - cg;
    c.control_per_s2 = thrust * c.moment_arm_m / c.inertia_kgm2;
    c.name = "t=" + std::to_string(c.t_s);
    out.push_back(c);
  }
  if (out.empty())
    throw std::runtime_error(airframe.source +
                             ": the nominal flight never leaves the rail under thrust, so it has "
                             "no flight condition for the margins");
  return out;
}

std::vector<FlightCondition> KeyConditions(const std::vector<FlightCondition>& along) {
  if (along.empty()) return {};
  FlightCondition rail = along.front();
  rail.name = "rail_exit";
  FlightCondition maxq = *std::max_element(along.begin(), along.end(),
                                           [](const FlightCondition& a, const FlightCondition& b) {
                                             return a.dynamic_pressure_pa < b.dynamic_pressure_pa;
                                           });
  maxq.name = "max_q";
  FlightCondition burnout = along.back();
  burnout.name = "burnout";
  return {rail, maxq, burnout};
}

double LowestDemandedHz(const std::vector<FlightCondition>& along) {
  if (along.size() < 2) return 0.0;
  const double controlled_s = along.back().t_s - along.front().t_s;
  // w T_c >= 2 rad: the crossover's mode turns through a third of a period in the ascent.
  constexpr double kLeastTurnRad = 2.0;
  return controlled_s > 0.0 ? kLeastTurnRad / (kTwoPi * controlled_s) : 0.0;
}

LoopTiming TimingFor(const Airframe& airframe, const Scenario& scenario, const fw::Config& config,
                     double step_s) {
  LoopTiming t;
  t.control_rate_hz = config.control_rate_hz;
  // The actuator and airframe at a 1 ms step unless told: the hardware's continuous lag within a
  // fraction of a degree of phase at the crossover.
  t.step_s = step_s > 0.0 ? step_s : 0.001;
  t.time_constant_s = airframe.gimbal.time_constant_s;
  t.update_hz = airframe.gimbal.update_hz;
  t.rate_limit_dps = airframe.gimbal.rate_limit_dps;
  t.sensor_latency_ticks = scenario.sensors.imu_latency ? 1 : 0;  // ImuSpec::latency_samples
  return t;
}

std::complex<double> OpenLoop(const fw::Config& config, const FlightCondition& c,
                              const LoopTiming& timing, double w_radps) {
  return Loop(BuildModel(config, c, timing), w_radps);
}

double ClosedLoopSpectralRadius(const fw::Config& config, const FlightCondition& c,
                                const LoopTiming& timing) {
  return SpectralRadius(BuildModel(config, c, timing));
}

Margins MarginsOfResponse(const std::function<Complex(double)>& loop, double w_lo, double w_hi,
                          double lowest_demanded_hz) {
  Margins r;
  r.gain_margin_db = r.gain_margin_low_db = kInf;
  r.phase_margin_deg = kInf;
  r.delay_margin_s = kInf;
  const double w_min = kTwoPi * std::max(lowest_demanded_hz, 0.0);
  constexpr int kPoints = 600;
  std::vector<double> w(kPoints);
  std::vector<Complex> L(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    const double f = static_cast<double>(i) / (kPoints - 1);
    w[i] = i == kPoints - 1 ? w_hi : w_lo * std::pow(w_hi / w_lo, f);
    L[i] = loop(w[i]);
  }
  auto log_mag = [&](double x) { return std::log(std::abs(loop(x))); };
  auto imag = [&](double x) { return loop(x).imag(); };
  double best_k_up = kInf, best_k_down = 0.0;
  auto phase_crossing = [&](double x) {
    const Complex l = loop(x);
    if (l.real() >= 0.0) return;
    const double k = 1.0 / std::abs(l);
    if (k > 1.0 && k < best_k_up) {
      best_k_up = k;
      r.phase_crossover_hz = x / kTwoPi;
    }
    if (k < 1.0) best_k_down = std::max(best_k_down, k);
  };
  for (int i = 0; i + 1 < kPoints; ++i) {
    const double m0 = std::log(std::abs(L[i])), m1 = std::log(std::abs(L[i + 1]));
    if ((m0 <= 0.0) != (m1 <= 0.0)) {
      const double wc = Refine(log_mag, w[i], w[i + 1]);
      if (wc < w_min) {
        ++r.left_out;
      } else {
        // The signed angle from -1 to L, in (-pi, pi]: positive when L lies ahead of -1 (lag
        // reaches it), negative when behind (lead reaches it first, lag after a further turn).
        const double ahead = std::remainder(std::arg(loop(wc)) + kPi, kTwoPi);
        const double lag = ahead >= 0.0 ? ahead : ahead + kTwoPi;
        const double tau = lag / wc;
        r.phase_margin_deg = std::min(r.phase_margin_deg, std::abs(ahead) * 180.0 / kPi);
        if (tau < r.delay_margin_s) {
          r.delay_margin_s = tau;
          r.crossover_hz = wc / kTwoPi;
        }
      }
    }
    const double i0 = L[i].imag(), i1 = L[i + 1].imag();
    if ((i0 <= 0.0) != (i1 <= 0.0) && (L[i].real() < 0.0 || L[i + 1].real() < 0.0))
      phase_crossing(Refine(imag, w[i], w[i + 1]));
  }
  // At the upper end: the discrete loop is real at Nyquist when the delay is whole ticks.
  if (std::abs(L.back().imag()) <= 1e-9 * std::abs(L.back())) phase_crossing(w_hi);
  if (best_k_up < kInf) r.gain_margin_db = 20.0 * std::log10(best_k_up);
  if (best_k_down > 0.0) r.gain_margin_low_db = -20.0 * std::log10(best_k_down);
  return r;
}

Margins ComputeMargins(const fw::Config& config, const FlightCondition& c,
                       const LoopTiming& timing) {
  const LoopModel m = BuildModel(config, c, timing);
  Margins r = MarginsOfResponse([&m](double w) { return Loop(m, w); }, kTwoPi * 0.01, kPi / m.T,
                                timing.lowest_demanded_hz);
  r.spectral_radius = SpectralRadius(m);
  r.stable = r.spectral_radius < 1.0;
  if (r.crossover_hz > 0.0)
    r.rate_limit_amplitude_deg =
        timing.rate_limit_dps / (kTwoPi * r.crossover_hz);  // (deg/s) / (rad/s) = deg
  if (!r.stable) {
    const double nan = std::nan("");
    r.gain_margin_db = r.gain_margin_low_db = r.phase_margin_deg = r.delay_margin_s = nan;
  }
  return r;
}

std::vector<double> StepResponse(const fw::Config& config, const FlightCondition& c,
                                 const LoopTiming& timing, double duration_s) {
  const LoopModel m = BuildModel(config, c, timing);
  const ClosedLoop cl{m, m.sensor_ticks, static_cast<int>(m.Phi.rows())};
  Eigen::VectorXd s = Eigen::VectorXd::Zero(cl.size());
  const long n = std::lround(duration_s / m.T);
  std::vector<double> out;
  out.reserve(static_cast<size_t>(n + 1));
  out.push_back(0.0);
  for (long k = 0; k < n; ++k) {
    s = cl.Tick(s, 1.0);
    out.push_back(s(0));
  }
  return out;
}

std::vector<double> MarginShortfalls(const std::vector<Margins>& margins,
                                     const MarginLimits& limits, double control_rate_hz) {
  std::vector<double> out;
  auto shortfall = [](double limit, double value) {
    if (!(limit > 0.0)) return -1.0;  // not required
    if (value == kInf) return -1.0;
    return std::max((limit - value) / limit, -1.0);
  };
  for (const Margins& mg : margins) {
    if (!mg.stable) {
      for (int i = 0; i < 4; ++i) out.push_back(1.0 + mg.spectral_radius);
      continue;
    }
    out.push_back(shortfall(limits.gain_margin_db(), mg.gain_margin_db));
    out.push_back(shortfall(limits.gain_margin_db(), mg.gain_margin_low_db));
    out.push_back(shortfall(limits.phase_margin_deg(), mg.phase_margin_deg));
    out.push_back(shortfall(limits.delay_margin_ticks(), mg.delay_margin_s * control_rate_hz));
  }
  return out;
}

}  // namespace tvc::tuner

namespace tvc::tuner {

bool MarginReport::meets(const MarginLimits& limits) const {
  const std::vector<double> s = MarginShortfalls(margins, limits, timing.control_rate_hz);
  return std::all_of(s.begin(), s.end(), [](double v) { return v <= 0.0; });
}

MarginReport MarginsAtKeyConditions(const Airframe& airframe, const Scenario& scenario,
                                    const fw::Config& config, double step_s) {
  MarginReport r;
  r.timing = TimingFor(airframe, scenario, config, step_s);
  const std::vector<FlightCondition> along = NominalConditions(airframe, config);
  r.timing.lowest_demanded_hz = LowestDemandedHz(along);
  r.conditions = KeyConditions(along);
  for (const FlightCondition& c : r.conditions)
    r.margins.push_back(ComputeMargins(config, c, r.timing));
  return r;
}

std::vector<Margins> MarginsAlong(const fw::Config& config, const LoopTiming& timing,
                                  const std::vector<FlightCondition>& along) {
  std::vector<Margins> out;
  out.reserve(along.size());
  for (const FlightCondition& c : along) out.push_back(ComputeMargins(config, c, timing));
  return out;
}

std::vector<std::string> MarginLines(const MarginReport& report) {
  std::vector<std::string> lines;
  for (size_t i = 0; i < report.conditions.size(); ++i) {
    const FlightCondition& c = report.conditions[i];
    const Margins& m = report.margins[i];
    char buf[256];
    if (!m.stable) {
      std::snprintf(buf, sizeof buf,
                    "%-9s t %5.2f s  V %5.1f m/s: closed loop UNSTABLE (spectral radius %.4f)",
                    c.name.c_str(), c.t_s, c.speed_mps, m.spectral_radius);
    } else {
      std::snprintf(buf, sizeof buf,
                    "%-9s t %5.2f s  V %5.1f m/s: GM +%.1f/-%.1f dB, PM %.1f deg, DM %.1f ms "
                    "(%.2f ticks), crossover %.2f Hz",
                    c.name.c_str(), c.t_s, c.speed_mps, m.gain_margin_db, m.gain_margin_low_db,
                    m.phase_margin_deg, 1e3 * m.delay_margin_s,
                    m.delay_margin_s * report.timing.control_rate_hz, m.crossover_hz);
    }
    std::string line = buf;
    if (m.stable && m.left_out > 0) {
      std::snprintf(buf, sizeof buf, "; %d crossover%s below %.2f Hz left out", m.left_out,
                    m.left_out == 1 ? "" : "s", report.timing.lowest_demanded_hz);
      line += buf;
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace tvc::tuner
