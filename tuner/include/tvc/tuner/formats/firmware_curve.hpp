// The curves the flight computer carries: the motor's thrust curve (the header's
// kThrustCurveTime_s and kThrustCurve_n) and the drag curve (kDragCurveMach, kDragCurveRatio),
// each simplified from the file's to the points the firmware holds.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "tvc/core/params.hpp"

namespace tvc::tuner {

// A thrust curve as the firmware carries it: piecewise linear from (0, 0), at most
// fw::kMaxThrustCurvePoints points.
struct FirmwareThrustCurve {
  std::vector<double> time_s;
  std::vector<double> thrust_n;
};

// The curve through (time_s, thrust_n) simplified to at most max_points points: the interior
// point whose removal changes the total impulse least (the area of the triangle it spans with
// its neighbours) is dropped until max_points remain (Visvalingam-Whyatt with the impulse as the
// measure); the first and the last points stay. The survivors are the original points, unless
// the impulse moved by more than 0.1 %: then the thrusts are scaled to restore it exactly. A curve
// not starting at t = 0 gets (0, 0) in front. Throws std::runtime_error on fewer than 2 points,
// times not strictly increasing, a negative or non-finite thrust, or max_points < 2.
FirmwareThrustCurve SimplifyThrustCurve(const std::vector<double>& time_s,
                                        const std::vector<double>& thrust_n, int max_points);
// The airframe's motor curve for the firmware (SimplifyThrustCurve to fw::kMaxThrustCurvePoints).
FirmwareThrustCurve FirmwareCurveForAirframe(const Airframe& airframe);

// A C_d(Mach) curve as the firmware carries it: Mach and C_d as multiples of the first point's.
struct FirmwareDragCurve {
  std::vector<double> mach;
  std::vector<double> ratio;
  std::size_t given_points = 0;  // of the curve it was made from
  // The largest |C_d difference| between the two piecewise-linear curves over every Mach (the
  // largest at the given points, where the difference's kinks are); 0 when nothing was removed.
  double max_cd_error = 0.0;
};

// `cd_mach` ((Mach, C_d), Mach increasing, at least one point) reduced to at most max_points
// (>= 2) of its points: the first and the last, then one at a time the given point farthest from
// the curve through those kept (the lowest Mach on a tie) until max_points are kept or the rest
// lie on it. A curve of max_points or fewer is kept whole.
FirmwareDragCurve SimplifyDragCurve(const std::vector<std::array<double, 2>>& cd_mach,
                                    int max_points);

}  // namespace tvc::tuner
