// The flight's attitude, velocity and thrust rebuilt from the log's sensors; see kinematics.hpp.
#include "kinematics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tvc/core/atmosphere.hpp"
#include "tvc/core/math.hpp"

namespace tvc::tuner::identify_detail {

namespace {

// The barometer's vertical speed: the least-squares slope of its altitude over +-0.25 s.
constexpr double kBaroHalfWindowS = 0.25;
// A clipped stretch's factor is chosen over the rows this long after it.
constexpr double kMatchS = 0.3;
// The thrust's smoothing: a Hann window of +-10 rows (0.2 s at 100 Hz) over the axial reading.
constexpr int kThrustHalfWindow = 10;

// The slope of y over t for the rows within half_s of row i (NaN with fewer than 3 rows).
double SlopeAround(const std::vector<double>& t, const std::vector<double>& y, std::size_t i,
                   double half_s) {
  std::size_t lo = i, hi = i;
  while (lo > 0 && t[i] - t[lo - 1] <= half_s) --lo;
  while (hi + 1 < t.size() && t[hi + 1] - t[i] <= half_s) ++hi;
  double st = 0.0, sy = 0.0, n = 0.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    if (!std::isfinite(y[k])) continue;
    st += t[k];
    sy += y[k];
    n += 1.0;
  }
  if (n < 3.0) return NAN;
  const double mt = st / n, my = sy / n;
  double stt = 0.0, sty = 0.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    if (!std::isfinite(y[k])) continue;
    stt += (t[k] - mt) * (t[k] - mt);
    sty += (t[k] - mt) * (y[k] - my);
  }
  return stt > 0.0 ? sty / stt : NAN;
}

}  // namespace

Kinematics RebuildKinematics(const LoggedFlight& log, const Vehicle& v, std::size_t a0,
                             std::size_t a1, const std::array<double, 3>& pad_bias, double site,
                             IdentifyResult& res) {
  const std::size_t m = a1 - a0 + 1;
  const std::vector<double>& t = log.time_s;
  const std::vector<std::array<double, 3>>& gyro = *log.gyro_radps;
  Kinematics kin;

  // The attitude: the pad's fused quaternion (the fusion is right at rest), then the gyro's
  // rates less their pad bias integrated, as the flight computer does in flight.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (log.q_WB) {
    const auto& q0 = (*log.q_WB)[a0 > 0 ? a0 - 1 : 0];
    q = Eigen::Quaterniond(q0[0], q0[1], q0[2], q0[3]).normalized();
  } else {
    res.notes.push_back("no quaternion columns: the pad attitude taken as vertical");
  }
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = a0 + k;
    if (k > 0) {
      const double h = t[i] - t[i - 1];
      Eigen::Vector3d w;
      for (std::size_t c = 0; c < 3; ++c) w[c] = 0.5 * (gyro[i][c] + gyro[i - 1][c]) - pad_bias[c];
      const double angle = w.norm() * h;
      if (angle > 0.0)
        q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized()))).normalized();
    }
    kin.q_WB.push_back(q);
  }

  const std::vector<std::array<double, 3>>& vel_log = *log.vel_W_mps;
  const std::vector<double>& mass = *log.mass_kg;
  const std::vector<double>& thrust_log = *log.thrust_n;
  if (!log.accel_mps2) {
    for (std::size_t k = 0; k < m; ++k) {
      const auto& u = vel_log[a0 + k];
      kin.vel_W.emplace_back(u[0], u[1], u[2]);
      kin.thrust_n.push_back(std::max(0.0, thrust_log[a0 + k]));
    }
    res.notes.push_back(
        "no accelerometer columns: the estimator's velocity and thrust are used as logged");
    return kin;
  }

  // The specific force in body axes; the axial reading's clipped rows and their stretches.
  const std::vector<std::array<double, 3>>& acc = *log.accel_mps2;
  const double clip =
      log.axial_accel_facts.clip_limit.value_or(std::numeric_limits<double>::infinity()) *
      ChannelFacts::kClipMargin;
  std::vector<Eigen::Vector3d> f(m);
  std::vector<char> clipped(m, 0);
  for (std::size_t k = 0; k < m; ++k) {
    const auto& a = acc[a0 + k];
    f[k] = Eigen::Vector3d(a[0], a[1], a[2]);
    clipped[k] = std::abs(a[2]) >= clip ? 1 : 0;
    kin.clipped_rows += clipped[k];
  }
  // The part of the axial force the clipped reading misses has the logged curve's shape: its
  // excess over the reading (uniform where the curve is under it).
  std::vector<double> excess(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    if (clipped[k])
      excess[k] = std::max(0.0, std::max(0.0, thrust_log[a0 + k]) / mass[a0 + k] - f[k].z());
  }
  const Eigen::Vector3d gravity(0.0, 0.0, -kG0);
  const auto& u0 = vel_log[a0];
  auto integrate = [&]() {
    kin.vel_W.assign(m, Eigen::Vector3d(u0[0], u0[1], u0[2]));
    Eigen::Vector3d a_prev = kin.q_WB[0] * f[0] + gravity;
    for (std::size_t k = 1; k < m; ++k) {
      const Eigen::Vector3d a = kin.q_WB[k] * f[k] + gravity;
      kin.vel_W[k] = kin.vel_W[k - 1] + 0.5 * (a_prev + a) * (t[a0 + k] - t[a0 + k - 1]);
      a_prev = a;
    }
  };
  std::vector<double> baro_vz(m);
  for (std::size_t k = 0; k < m; ++k)
    baro_vz[k] = SlopeAround(t, log.altitude_agl_m, a0 + k, kBaroHalfWindowS);

  int stretches = 0;
  std::vector<double> factors;
  for (std::size_t k = 0; k < m;) {
    if (!clipped[k]) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end + 1 < m && clipped[end + 1]) ++end;
    double shape_sum = 0.0;
    for (std::size_t j = k; j <= end; ++j) shape_sum += excess[j];
    if (!(shape_sum > 0.0))
      for (std::size_t j = k; j <= end; ++j) excess[j] = 1.0;
    // The vertical speed's mismatch against the barometer's just after the stretch, with the
    // stretch's reading as clipped; the factor is linear in it.
    integrate();
    double mismatch = 0.0, gain = 0.0;
    int rows = 0;
    double effect = 0.0;  // the vertical speed one unit of the factor adds by the stretch's end
    for (std::size_t j = k; j <= end; ++j) {
      const double h = j > 0 ? t[a0 + j] - t[a0 + j - 1] : 0.0;
      effect += (kin.q_WB[j] * Eigen::Vector3d(0.0, 0.0, excess[j])).z() * h;
    }
    for (std::size_t j = end + 1; j < m && t[a0 + j] - t[a0 + end] <= kMatchS && !clipped[j]; ++j) {
      if (!std::isfinite(baro_vz[j])) continue;
      mismatch += kin.vel_W[j].z() - baro_vz[j];
      gain += effect;
      ++rows;
    }
    const double factor = rows > 0 && gain > 0.0 ? std::max(0.0, -mismatch / gain) : 1.0;
    for (std::size_t j = k; j <= end; ++j) f[j].z() += factor * excess[j];
    factors.push_back(factor);
    ++stretches;
    k = end + 1;
  }
  integrate();
  if (stretches > 0) {
    std::string list;
    for (double x : factors) list += (list.empty() ? "" : ", ") + fmt::format("{:.3g}", x);
    res.notes.push_back(fmt::format(
        "{} rows of the axial acceleration at its clip limit ({} stretch{}): the force they miss "
        "taken as the logged thrust's excess times {} (the barometer's vertical speed after "
        "each)",
        kin.clipped_rows, stretches, stretches == 1 ? "" : "es", list));
  }

  // The thrust: m f + D, the axial force smoothed.
  kin.thrust_n.assign(m, 0.0);
  std::vector<double> raw(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = a0 + k;
    const double speed = kin.vel_W[k].norm();
    const double h = site + log.altitude_agl_m[i];
    const double mach = speed / SpeedOfSound(h);
    const double cd = v.cd * v.DragCurveAt(thrust_log[i])->Ratio(mach);
    raw[k] = mass[i] * f[k].z() + 0.5 * AirDensity(h) * speed * speed * v.reference_area * cd;
  }
  for (std::size_t k = 0; k < m; ++k) {
    double sum = 0.0, norm = 0.0;
    for (int j = -kThrustHalfWindow; j <= kThrustHalfWindow; ++j) {
      const auto r = static_cast<std::ptrdiff_t>(k) + j;
      if (r < 0 || r >= static_cast<std::ptrdiff_t>(m)) continue;
      const double c = 0.5 * (1.0 + std::cos(kPi * j / (kThrustHalfWindow + 1)));
      sum += c * raw[static_cast<std::size_t>(r)];
      norm += c;
    }
    kin.thrust_n[k] = std::max(0.0, sum / norm);
  }
  return kin;
}

}  // namespace tvc::tuner::identify_detail
