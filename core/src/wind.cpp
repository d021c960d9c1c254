#include "tvc/core/wind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tvc {

WindField::WindField(const WindDraw& draw, Rng rng, const AtmosphereProfile* profile,
                     double profile_offset_m)
    : draw_(draw), turbulence_(rng), profile_(profile), profile_offset_m_(profile_offset_m) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error("wind: " + what);
  };
  require(std::isfinite(draw.speed_mps) && draw.speed_mps >= 0.0,
          "speed_mps must be finite and >= 0, got " + std::to_string(draw.speed_mps));
  require(std::isfinite(draw.from_direction_rad), "direction must be finite");
  require(std::isfinite(draw.reference_height_m) && draw.reference_height_m > 0.0,
          "reference_height_m must be > 0, got " + std::to_string(draw.reference_height_m));
  require(std::isfinite(draw.shear_exponent) && draw.shear_exponent >= 0.0,
          "shear_exponent must be >= 0, got " + std::to_string(draw.shear_exponent));
  require(std::isfinite(draw.turbulence_scale) && draw.turbulence_scale >= 0.0,
          "turbulence_scale must be >= 0, got " + std::to_string(draw.turbulence_scale));
  // From-direction theta (clockwise from North) points to (sin theta, cos theta) in (East, North);
  // the air moves the other way.
  along_W_ =
      Eigen::Vector3d(-std::sin(draw.from_direction_rad), -std::cos(draw.from_direction_rad), 0.0);
  cross_W_ = Eigen::Vector3d(-along_W_.y(), along_W_.x(), 0.0);
  draw_along_W_ = along_W_;
  w20_mps_ = profile_ != nullptr ? SteadyWind(kW20Height).norm() : SteadySpeed(kW20Height);
  turbulent_ = draw.turbulence && draw.turbulence_scale > 0.0 && w20_mps_ > 0.0;
  Refresh(kProfileFloor);
  Evaluate(kProfileFloor, 0.0);
}

double WindField::SteadySpeed(double altitude_agl_m) const {
  const double h = altitude_agl_m > kProfileFloor ? altitude_agl_m : kProfileFloor;
  if (draw_.speed_mps == 0.0) return 0.0;
  return draw_.speed_mps * std::pow(h / draw_.reference_height_m, draw_.shear_exponent);
}

Eigen::Vector3d WindField::SteadyWind(double altitude_agl_m) const {
  const double h = altitude_agl_m > kProfileFloor ? altitude_agl_m : kProfileFloor;
  const Eigen::Vector3d draw_wind = SteadySpeed(h) * draw_along_W_;
  if (profile_ == nullptr) return draw_wind;
  return profile_->Wind(altitude_agl_m + profile_offset_m_) + draw_wind;
}

void WindField::Refresh(double h) {
  h_cached_ = h;
  speed_cached_ = SteadySpeed(h);
  dspeed_dh_ = draw_.shear_exponent * speed_cached_ / h;
  if (profile_ != nullptr && turbulent_) {
    // The turbulence's axes follow the total steady wind at this height.
    const Eigen::Vector3d steady = SteadyWind(h);
    if (steady.norm() > 0.0) {
      along_W_ = steady / steady.norm();
      cross_W_ = Eigen::Vector3d(-along_W_.y(), along_W_.x(), 0.0);
    }
  }
  if (turbulent_) {
    dryden_ = DrydenScales(h, w20_mps_);
    dryden_.sigma_u *= draw_.turbulence_scale;
    dryden_.sigma_v *= draw_.turbulence_scale;
    dryden_.sigma_w *= draw_.turbulence_scale;
  }
}

void WindField::Step(double dt, double altitude_agl_m, double airspeed_mps) {
  const double h = altitude_agl_m > kProfileFloor ? altitude_agl_m : kProfileFloor;  // NaN: floor
  if (std::abs(h - h_cached_) > kRefreshFraction * h_cached_) Refresh(h);
  if (turbulent_) turbulence_.Step(dt, airspeed_mps, dryden_);
  // The profile's wind at the vehicle's own height (the power law's floor is the draw's alone).
  Evaluate(h, std::isfinite(altitude_agl_m) ? altitude_agl_m : kProfileFloor);
}

void WindField::Evaluate(double h, double z) {
  const double U = speed_cached_ + dspeed_dh_ * (h - h_cached_);
  Eigen::Vector3d uvw = Eigen::Vector3d::Zero();
  if (turbulent_) uvw = turbulence_.uvw();
  if (profile_ == nullptr) {
    wind_W_ = (U + uvw.x()) * along_W_ + uvw.y() * cross_W_ + Eigen::Vector3d(0.0, 0.0, uvw.z());
    return;
  }
  wind_W_ = U * draw_along_W_ + uvw.x() * along_W_ + uvw.y() * cross_W_ +
            Eigen::Vector3d(0.0, 0.0, uvw.z()) + profile_->Wind(z + profile_offset_m_);
}

}  // namespace tvc
