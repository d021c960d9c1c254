// The project's one copy of pi, standard gravity, the degree/radian factors and the imperial units
// met in logs and data sheets: in double for the simulator, the tuner and the header's figures, in
// float for the flight software. Every other file names these instead of writing the numbers
// again; core/math.hpp re-exports them into namespace tvc.
//
// The float constants are the values the flight software has always flown: float(pi), 9.80665f,
// one degree as float(pi) / 180 in float (equal to float(pi / 180), checked below) and 180 / pi
// rounded once from double (180.0f / float(pi) is one ulp smaller, so it is not that constant).
// A conversion keeps the order of its operations when it moves to these names: x * 180.0 / kPi
// and x * kRadToDeg may differ in the last bit.
//
// Portable: plain constexpr data, no host code (the firmware build includes it).
#pragma once

namespace tvc::units {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kG0 = 9.80665;  // standard gravity, m/s^2 (docs/DESIGN.md, "Frames")
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kFoot = 0.3048;                 // m, the international foot (exact)
inline constexpr double kPoundForce = 4.4482216152605;  // N, lbf (exact)

inline constexpr float kPiF = static_cast<float>(kPi);
inline constexpr float kG0F = 9.80665f;
inline constexpr float kDegToRadF = kPiF / 180.0f;
inline constexpr float kRadToDegF = static_cast<float>(kRadToDeg);

static_assert(kG0F == static_cast<float>(kG0), "one g0 in both precisions");
static_assert(kDegToRadF == static_cast<float>(kDegToRad), "one degree in both precisions");

}  // namespace tvc::units
