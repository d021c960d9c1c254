// The launch day's atmosphere of atmosphere_profile.hpp: the checks and the monotone slopes.
#include "tvc/core/atmosphere_profile.hpp"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "tvc/core/math.hpp"

namespace tvc {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

AtmosphereProfile::Curve AtmosphereProfile::Monotone(const std::vector<double>& x,
                                                     const std::vector<double>& y) {
  const std::size_t n = x.size();
  Curve c;
  c.y = y;
  c.m.assign(n, 0.0);
  std::vector<double> d(n - 1);  // secants
  for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  c.m.front() = d.front();
  c.m.back() = d.back();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0.0) continue;  // a turn or a flat: slope 0, no overshoot
    // Fritsch-Butland weights (the interval lengths), as MATLAB's pchip: the weighted harmonic
    // mean of the two secants, which lies between them and keeps the cubic monotone.
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
    c.m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
  }
  // The end slopes are the end secants; where that would overshoot (the neighbouring slope of the
  // other sign or more than three times the secant), Fritsch-Carlson's bound.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (d[i] == 0.0) {
      c.m[i] = 0.0;
      c.m[i + 1] = 0.0;
      continue;
    }
    const double a = c.m[i] / d[i], b = c.m[i + 1] / d[i];
    if (a < 0.0) c.m[i] = 0.0;
    if (b < 0.0) c.m[i + 1] = 0.0;
    const double r = a * a + b * b;
    if (r > 9.0) {
      const double tau = 3.0 / std::sqrt(r);
      c.m[i] = tau * a * d[i];
      c.m[i + 1] = tau * b * d[i];
    }
  }
  return c;
}

AtmosphereProfile::AtmosphereProfile(std::vector<AtmosphereLevel> levels, Datum datum,
                                     const std::string& what)
    : datum_(datum), levels_(std::move(levels)) {
  auto fail = [&](std::size_t i, const std::string& why) {
    throw std::runtime_error(what + ": level " + std::to_string(i + 1) + ": " + why);
  };
  if (levels_.size() < 2)
    throw std::runtime_error(what + ": at least two levels are needed, got " +
                             std::to_string(levels_.size()));
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    const AtmosphereLevel& l = levels_[i];
    if (!std::isfinite(l.height_m) || !std::isfinite(l.temperature_k) ||
        !std::isfinite(l.pressure_pa) || !std::isfinite(l.wind_east_mps) ||
        !std::isfinite(l.wind_north_mps))
      fail(i, "not a finite number");
    if (!(l.temperature_k > 0.0))
      fail(i, "temperature " + Num(l.temperature_k) + " K: must be > 0");
    if (!(l.pressure_pa > 0.0)) fail(i, "pressure " + Num(l.pressure_pa) + " Pa: must be > 0");
    if (i > 0 && !(l.height_m > levels_[i - 1].height_m))
      fail(i, "height " + Num(l.height_m) + " m: the heights must ascend (the level before is at " +
                  Num(levels_[i - 1].height_m) + " m)");
    if (i > 0 && !(l.pressure_pa < levels_[i - 1].pressure_pa))
      fail(i, "pressure " + Num(l.pressure_pa) +
                  " Pa: must fall with height (the level below has " +
                  Num(levels_[i - 1].pressure_pa) + " Pa)");
  }
  if (datum_ == Datum::kPad && levels_.front().height_m > 0.0)
    fail(0, "height " + Num(levels_.front().height_m) +
                " m: the first level must lie at or below the pad (height 0)");
  std::vector<double> t, lp, e, n;
  for (const AtmosphereLevel& l : levels_) {
    x_.push_back(l.height_m);
    t.push_back(l.temperature_k);
    lp.push_back(std::log(l.pressure_pa));
    e.push_back(l.wind_east_mps);
    n.push_back(l.wind_north_mps);
  }
  temperature_ = Monotone(x_, t);
  log_pressure_ = Monotone(x_, lp);
  wind_east_ = Monotone(x_, e);
  wind_north_ = Monotone(x_, n);
}

AtmosphereProfile AtmosphereProfile::FromRows(const std::vector<std::vector<double>>& rows,
                                              const std::string& what) {
  std::vector<AtmosphereLevel> levels;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<double>& r = rows[i];
    const std::string row = what + ": row " + std::to_string(i + 1) + ": ";
    if (r.size() != 5)
      throw std::runtime_error(row + "expected 5 numbers [height_m, temperature_K, pressure_Pa, " +
                               "wind_speed_mps, wind_from_deg], got " + std::to_string(r.size()));
    for (double v : r)
      if (!std::isfinite(v)) throw std::runtime_error(row + "not a finite number");
    if (r[3] < 0.0)
      throw std::runtime_error(row + "wind speed " + Num(r[3]) + " m/s: must be >= 0");
    // The wind blows from r[4] (clockwise from North): the air moves toward the opposite way.
    const double from = r[4] * kPi / 180.0;
    levels.push_back({r[0], r[1], r[2], -r[3] * std::sin(from), -r[3] * std::cos(from)});
  }
  try {
    return AtmosphereProfile(std::move(levels), Datum::kPad, what);
  } catch (const std::runtime_error& e) {
    // Levels are the rows here: say "row".
    std::string m = e.what();
    const std::string level = what + ": level ";
    if (m.rfind(level, 0) == 0) m = what + ": row " + m.substr(level.size());
    throw std::runtime_error(m);
  }
}

}  // namespace tvc
