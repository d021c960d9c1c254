// The motor's thrust curve for the flight computer (the header's kThrustCurveTime_s and
// kThrustCurve_n): the file's curve simplified to the points the firmware holds.
#pragma once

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

}  // namespace tvc::tuner
