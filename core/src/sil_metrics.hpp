// The flight figures a SIL flight accumulates tick by tick (internal to core/src/sil.cpp).
//
// Over the powered ascent (from rail exit to burnout, in free flight): the tilt's RMS and maximum,
// the control ticks the gimbal sat saturated, the RMS rate of the commanded gimbal angles, and a
// tilt beyond the loss-of-control limit; the horizontal drift at the first tick past apogee; the
// largest roll rate of the whole flight.
// Finish turns them and the simulator's events into the figures of FlightMetrics.
#pragma once

#include <array>

#include "tvc/core/rocket_sim.hpp"
#include "tvc/core/sil.hpp"
#include "tvc/core/vehicle.hpp"

namespace tvc {

class SilMetrics {
 public:
  // tick_s: the control tick; burnout_s: the motor's burnout (sim time); the loss-of-control tilt
  // from SilOptions::loss_of_control_tilt_deg.
  SilMetrics(double tick_s, double burnout_s, double loss_of_control_tilt_deg);

  // One control tick at flight time t: the world as the flight computer read it, whether the
  // gimbal sits saturated, and the gimbal angles it commanded.
  void AddTick(double t, const RocketSim& sim, bool gimbal_saturated,
               const std::array<double, 2>& cmd_rad);

  // The flight's figures into m at the end of the flight (finite: every state stayed finite);
  // not the events, the deployments or the faults.
  void Finish(const RocketSim& sim, const Vehicle& vehicle, bool finite, FlightMetrics& m) const;

 private:
  bool Powered(double t, const RocketSim& sim) const;
  void AddPowered(double tilt_deg, bool gimbal_saturated, const std::array<double, 2>& cmd_rad);
  void FinishPowered(FlightMetrics& m) const;

  double tick_s_;
  double burnout_s_;
  double loss_of_control_tilt_deg_;
  std::array<double, 2> last_cmd_{0.0, 0.0};
  bool have_last_cmd_ = false;
  double tilt_sq_ = 0.0;
  double tilt_max_ = 0.0;
  double rate_sq_ = 0.0;
  long powered_ticks_ = 0;
  long saturated_ticks_ = 0;
  bool loss_of_control_ = false;
  bool apogee_seen_ = false;
  double drift_at_apogee_m_ = 0.0;
  double max_roll_rate_ = 0.0;
};

}  // namespace tvc
