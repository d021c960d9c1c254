// What the stages of the identification share: the prepared samples of the window, the
// parameters and their priors (identify.hpp).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace tvc::tuner::identify_detail {

// Global parameters (both axes): ln tau, ln R, L (the delay from a row's time to its command's
// latch, in the gyro's time), ln s, the servo's deadband (total width, rad), the wind, the
// linkage's backlash.
enum Global : int {
  kLnTau = 0,
  kLnRate = 1,
  kDelay = 2,
  kLnScale = 3,
  kPlay = 4,
  kWindX = 5,  // the wind, launch frame x and y (m/s, the direction it blows to)
  kWindY = 6,
  kBacklash = 7,  // the linkage's backlash (total width, rad), between the horn and the nozzle
  kGlobalCount = 8
};
// Per-axis parameters: d0 (rad), b (rad/s), the incidence's offset (rad: the IMU's mounting
// and the estimator's velocity frame against the body's axis).
enum PerAxis : int { kZero = 0, kBias = 1, kIncidence = 2, kPerAxisCount = 3 };

constexpr int kAxes = 2;

// The window's rows, all at the log's times.
struct AxisData {
  std::vector<double> command;  // rad, as logged
  std::vector<double> latched;  // the command as the servo driver latches it: rounded, clamped
  std::vector<double> gyro;     // rad/s, as logged
  // The aerodynamic moment's direction per row: K_a (incidence + c_x w_x + c_y w_y), the
  // incidence the estimator's velocity's in the gyro's attitude (rad), c the wind's (s/m).
  std::vector<double> incidence;
  std::vector<std::array<double, 2>> wind_coef;
  // The bias the attitude was integrated with (the pad's): a fitted bias b moves the attitude,
  // and with it the incidence, by (b - pad_bias) (t - t[0]).
  double pad_bias = 0.0;
};

struct Segment {
  int first = 0;  // row of its initial rate
  int last = 0;   // last row it predicts (inclusive)
};

struct IdData {
  std::vector<double> t;          // log time, s
  std::vector<double> control;    // B = T l / I', 1/s^2 per rad of gimbal
  std::vector<double> stiffness;  // K_a, 1/s^2
  std::vector<double> damping;    // K_q, 1/s (negative: against the rate)
  std::vector<double> speed;      // V, m/s
  std::array<AxisData, kAxes> axis;
  std::vector<Segment> segments;
  double substep_s = 0.005;
  double warmup_s = 0.3;  // the servo simulated this long before a segment's first row
};

struct Parameters {
  std::array<double, kGlobalCount> global{};
  std::array<std::array<double, kPerAxisCount>, kAxes> axis{};
  std::vector<std::array<double, kAxes>> start_rate;  // per segment
  // Per segment: a constant moment (rad/s^2) on top of the modelled ones, the slow part of what
  // the model leaves out (turbulence's gusts, the flown rocket's inertia and CG against the
  // file's), with a prior about 0 (Priors::segment_moment_w).
  std::vector<std::array<double, kAxes>> moment;
};

struct Priors {
  Parameters centre;
  std::array<double, kGlobalCount> global_w{};  // 0: no prior
  std::array<std::array<double, kPerAxisCount>, kAxes> axis_w{};
  std::vector<double> segment_moment_w;  // per segment: its moment's prior width (empty: held at 0)
};

struct Problem {
  IdData data;
  Parameters x;
  Priors prior;
  std::array<double, kAxes> sigma{};  // the gyro residuals' sigma per axis
  // Per row and axis: the Huber loss's weight (iteratively reweighted; 1 in least squares) times
  // the row's own (0: the gyro clipped there).
  std::array<std::vector<double>, kAxes> weight;
  std::array<std::vector<double>, kAxes> row_weight;
  bool delay_free = true;
  int skip_segment = -1;  // >= 0: that segment's rows left out (the jackknife)
};

}  // namespace tvc::tuner::identify_detail
