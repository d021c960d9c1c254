#include "tvc/core/sil.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tvc/core/faults.hpp"
#include "tvc/core/gimbal_actuator.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/physics_step.hpp"
#include "tvc/core/sensors.hpp"
#include "tvc/core/vehicle.hpp"
#include "tvc/core/wind.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/log_format.hpp"
#include "tvc/fw/persist.hpp"

namespace tvc {

namespace {

// The flight computer's log, kept in memory (the tuner writes it to flight.csv), or dropped
// (keep = false: a flight with an SD failure to inject but no log to record). While `failing`,
// writes are lost and the sink reports the failure, as a failing SD card does.
class StringSink final : public fw::LogSink {
 public:
  StringSink(std::string& out, bool keep) : out_(out), keep_(keep) {}
  void Write(const char* data, size_t n) override {
    if (failing) {
      failed_ = true;
      return;
    }
    failed_ = false;
    // After a reset the new flight computer starts its log again: one log, one header.
    if (skip_header && (data == fw::kLogVersionLine || data == fw::kLogColumns ||
                        (n > 9 && std::memcmp(data, "# gains: ", 9) == 0)))
      return;
    if (keep_) out_.append(data, n);
  }
  bool ok() const override { return !failed_; }
  bool failing = false;
  bool skip_header = false;

 private:
  std::string& out_;
  bool keep_;
  bool failed_ = false;
};

fw::ImuSample ToFirmware(const ImuReading& r) {
  fw::ImuSample s{};
  for (int i = 0; i < 3; ++i) {
    s.accel_mps2[i] = static_cast<float>(r.accel_B[i]);
    s.lin_accel_mps2[i] = static_cast<float>(r.lin_accel_B[i]);
    s.gyro_radps[i] = static_cast<float>(r.gyro_B[i]);
  }
  s.quat_wxyz[0] = static_cast<float>(r.q_fused_WB.w());
  s.quat_wxyz[1] = static_cast<float>(r.q_fused_WB.x());
  s.quat_wxyz[2] = static_cast<float>(r.q_fused_WB.y());
  s.quat_wxyz[3] = static_cast<float>(r.q_fused_WB.z());
  s.valid = r.valid;
  return s;
}

bool Finite(const RocketSim& sim) {
  return sim.p_W().allFinite() && sim.v_W().allFinite() && sim.w_B().allFinite() &&
         sim.q_WB().coeffs().allFinite();
}

// Everything one flight keeps while it runs.
struct FlightLoop {
  const SilOptions& opt;
  const Vehicle& vehicle;
  RocketSim sim;
  WindField wind;
  ImuModel imu;
  Barometer baro;
  GimbalActuator gimbal;
  Rng loop_rng;
  double loop_jitter_s;
  const fw::Config& config;
  fw::MemoryFlightStore store;  // outlives every FlightComputer of the flight
  fw::FlightComputer fc;
  FlightRecord& record;
  std::string log_text;
  StringSink sink;
  FaultInjector faults;
  bool use_sink;  // a log to record, or an SD failure to inject
  double main_altitude_m;
  double ejection_at_s;  // the motor's ejection charge (sim time), or -1

  double tick_s;
  double pad_time_s;
  int substeps;
  // SilOptions::margin.extra_delay_s: the nozzle angles of the last steps, a ring buffer.
  std::vector<std::array<double, 2>> delay_line;
  size_t delay_next = 0;
  bool drogue = false;
  bool main = false;
  fw::FlightState last_state = fw::FlightState::kInitial;
  bool last_pyro_drogue = false;
  bool last_pyro_main = false;
  double drogue_fire_t = -1.0;
  double main_fire_t = -1.0;
  double main_fire_height_m = 0.0;
  bool pyro_on_pad = false;
  bool apogee_seen = false;
  long fc_tick = 0;           // the flight computer's control ticks so far (pad included)
  long down_until_tick = -1;  // reset: no Update before this tick
  bool reset_event = false;
  fw::Outputs held{};
  double last_cmd[2] = {0.0, 0.0};
  bool have_last_cmd = false;
  // Powered-ascent sums.
  double tilt_sq = 0.0;
  double tilt_max = 0.0;
  double rate_sq = 0.0;
  long powered_ticks = 0;
  long saturated_ticks = 0;

  FlightLoop(const Airframe& a, const fw::Config& config_in, const Disturbances& d,
             const SilOptions& o, const Vehicle& v, FlightRecord& r)
      : opt(o),
        vehicle(v),
        sim(v, o.step_s),
        wind(MakeWindField(d)),
        imu(MakeImu(d)),
        baro(MakeBarometer(d, a.site.elevation_m)),
        gimbal(MakeGimbalActuator(a.gimbal, d)),
        loop_rng(Rng::FromKey(d.loop_key)),
        loop_jitter_s(d.loop_jitter_s),
        config(config_in),
        fc(config_in, &store),
        record(r),
        sink(log_text, o.record_log),
        faults(d.faults),
        use_sink(o.record_log || d.faults[FaultKind::kSdFailure].active),
        main_altitude_m(a.recovery.main_altitude_m),
        ejection_at_s(d.ejection_delay_s ? v.ignition_time_s + v.burn_time + *d.ejection_delay_s
                                         : -1.0),
        tick_s(1.0 / static_cast<double>(config_in.control_rate_hz)),
        pad_time_s(PadTime(config_in, d, o)) {
    fc.SetArmed(true);  // the SIL flies armed; a reset keeps it (the saved flight)
    substeps = PhysicsStepsPerTick(sim.step(), tick_s);
    if (substeps < 1)
      throw std::runtime_error("SIL: the physics step must divide the control tick");
    if (!(o.margin.extra_delay_s >= 0.0 && o.margin.extra_delay_s <= 1.0) ||
        !std::isfinite(o.margin.command_gain))
      throw std::runtime_error("SIL: extra_delay_s must lie in [0, 1] s, command_gain be finite");
    const long delay_steps = std::lround(o.margin.extra_delay_s / sim.step());
    if (delay_steps > 0) delay_line.assign(static_cast<size_t>(delay_steps), gimbal.angles_rad());
  }

  // The nozzle angles the airframe sees this step: the physics step holds the gimbal constant,
  // at its mean over the step (after SilOptions::margin.extra_delay_s).
  std::array<double, 2> AppliedGimbal() {
    const std::array<double, 2> now = gimbal.mean_angles_rad();
    if (delay_line.empty()) return now;
    const std::array<double, 2> old = delay_line[delay_next];
    delay_line[delay_next] = now;
    delay_next = (delay_next + 1) % delay_line.size();
    return old;
  }

  double AirSpeed() const { return (sim.v_W() - wind.wind_W()).norm(); }

  void AddEvent(const char* name, double t) {
    FlightMetrics& m = record.metrics;
    if (m.event_count < static_cast<int>(m.events.size()))
      m.events[static_cast<size_t>(m.event_count++)] = {name, t, sim.p_W().z()};
  }

  // The loop's start delay of the next control tick: uniform [0, loop_jitter_s].
  double LoopDelay() { return loop_jitter_s > 0.0 ? loop_rng.Uniform(0.0, loop_jitter_s) : 0.0; }

  // One control tick due at flight-computer time t_fc, starting `delay` late (it reads the sensors
  // then, and its command leaves then); `truth` is the world at t_fc; t is the flight time (from
  // the igniter command) the faults are timed by. The faults act between the models and the
  // flight computer; a skipped tick (loop overrun) leaves the outputs as they were.
  fw::Outputs ControlTick(double t_fc, double delay, double t, const ImuTruth& truth, double height,
                          double airspeed) {
    const double t_read = t_fc + delay;
    const ImuReading imu_r = imu.Sample(truth, t_read);
    const BaroReading baro_r = baro.Sample(t_read, height, airspeed);
    const long tick = fc_tick++;
    if (tick == opt.test.reset_at_tick) {
      down_until_tick = tick + std::lround(opt.test.reset_down_s / tick_s);
      held.pyro_drogue = held.pyro_main = false;  // the gates drop with the processor
      reset_event = true;
    }
    if (tick < down_until_tick) return held;  // the sensors run on; nobody reads them
    if (tick == down_until_tick) {
      fc = fw::FlightComputer(config, &store);
      sink.skip_header = true;
    }
    fw::Inputs in{};
    in.time_us = static_cast<uint32_t>(std::llround(t_read * 1e6));
    in.imu = ToFirmware(imu_r);
    in.baro = {static_cast<float>(baro_r.altitude_m), baro_r.fresh, baro_r.valid};
    faults.Sensors(t, in);
    if (faults.SkipTick(t)) return held;
    sink.failing = faults.SinkFails(t);
    held =
        opt.flight_software ? opt.flight_software(in) : fc.Update(in, use_sink ? &sink : nullptr);
    return held;
  }

  // The servos take the command (through a stuck or slow servo's fault), multiplied by
  // SilOptions::margin.command_gain.
  void Command(const fw::Outputs& out, double t, double t_arrive = -1e300) {
    double x = out.gimbal_x_rad, y = out.gimbal_y_rad;
    faults.Servo(t, tick_s, x, y);
    gimbal.Command(opt.margin.command_gain * x, opt.margin.command_gain * y, t_arrive);
  }

  void Judge(const fw::Outputs& out, double t) {
    if (reset_event) {
      AddEvent("RESET", t);
      reset_event = false;
    }
    if (out.state != last_state) {
      AddEvent(fw::StateName(out.state), t);
      last_state = out.state;
    }
    const bool on_pad = sim.phase() == FlightPhase::kPad;
    if (out.pyro_drogue && !last_pyro_drogue) {
      AddEvent("PYRO_DROGUE", t);
      if (drogue_fire_t < 0.0) drogue_fire_t = t;
      if (on_pad) pyro_on_pad = true;
    }
    if (out.pyro_main && !last_pyro_main) {
      AddEvent("PYRO_MAIN", t);
      if (main_fire_t < 0.0) {
        main_fire_t = t;
        main_fire_height_m = sim.p_W().z();
      }
      if (on_pad) pyro_on_pad = true;
    }
    last_pyro_drogue = out.pyro_drogue;
    last_pyro_main = out.pyro_main;
    if (!on_pad) {
      if (out.pyro_drogue) drogue = true;
      if (out.pyro_main) main = true;
    }
  }

  void Record(double t, const fw::Outputs& out) {
    if (!opt.record_truth) return;
    TruthRow row;
    row.t_s = t;
    const Eigen::Vector3d& p = sim.p_W();
    const Eigen::Vector3d& v = sim.v_W();
    const Eigen::Quaterniond& q = sim.q_WB();
    const Eigen::Vector3d& w = sim.w_B();
    row.p_W = {p.x(), p.y(), p.z()};
    row.v_W = {v.x(), v.y(), v.z()};
    row.q_WB = {q.w(), q.x(), q.y(), q.z()};
    row.w_B = {w.x(), w.y(), w.z()};
    row.mass_kg = sim.mass();
    row.thrust_n = sim.thrust();
    row.alpha_deg = sim.angle_of_attack() * kRadToDeg;
    row.mach = sim.mach();
    row.tilt_deg = sim.tilt() * kRadToDeg;
    row.gimbal_cmd_x_rad = out.gimbal_x_rad;
    row.gimbal_cmd_y_rad = out.gimbal_y_rad;
    row.gimbal_x_rad = gimbal.angle_x_rad();
    row.gimbal_y_rad = gimbal.angle_y_rad();
    const Eigen::Vector3d& wd = wind.wind_W();
    row.wind_W = {wd.x(), wd.y(), wd.z()};
    row.state = static_cast<int>(out.state);
    record.truth.push_back(row);
  }

  void Accumulate(double t, const fw::Outputs& out) {
    const FlightEvents& ev = sim.events();
    const double burnout = vehicle.ignition_time_s + vehicle.burn_time;
    const bool powered = ev.rail_exit_time >= 0.0 && t >= ev.rail_exit_time && t <= burnout &&
                         sim.phase() == FlightPhase::kFreeFlight;
    const double cmd[2] = {out.gimbal_x_rad, out.gimbal_y_rad};
    if (powered) {
      const double tilt_deg = sim.tilt() * kRadToDeg;
      tilt_sq += tilt_deg * tilt_deg;
      tilt_max = std::max(tilt_max, tilt_deg);
      if (gimbal.saturated()) ++saturated_ticks;
      if (have_last_cmd) {
        for (int i = 0; i < 2; ++i) {
          const double rate = (cmd[i] - last_cmd[i]) / tick_s * kRadToDeg;
          rate_sq += rate * rate;
        }
      }
      ++powered_ticks;
      if (tilt_deg > opt.loss_of_control_tilt_deg) record.metrics.loss_of_control = true;
    }
    last_cmd[0] = cmd[0];
    last_cmd[1] = cmd[1];
    have_last_cmd = true;
    if (!apogee_seen && ev.apogee_time >= 0.0) {
      apogee_seen = true;
      record.metrics.drift_at_apogee_m = sim.p_W().head<2>().norm();
    }
  }

  void Run() {
    FlightMetrics& m = record.metrics;
    // A free start sits on the pad at its start attitude, so the IMU's fusion has converged on
    // it by the time the flight begins.
    Eigen::Quaterniond q_start = sim.q_WB();
    if (opt.test.free_start) {
      const SilTestHooks::FreeStart& fs = *opt.test.free_start;
      q_start = TiltedAttitude(fs.tilt_rad, fs.tilt_azimuth_rad) *
                Eigen::Quaterniond(Eigen::AngleAxisd(fs.roll_rad, Eigen::Vector3d::UnitZ()));
      sim.SetInitialAttitude(q_start);
    }
    // Pad: the flight computer calibrates while the rocket sits still (no physics to step).
    const Eigen::Quaterniond q_pad = sim.q_WB();
    const ImuTruth pad_truth{0.0, q_pad.conjugate() * Eigen::Vector3d(0.0, 0.0, kG0),
                             Eigen::Vector3d::Zero(), q_pad};
    const long pad_ticks = std::lround(pad_time_s / tick_s);
    for (long k = 0; k < pad_ticks; ++k) {
      ImuTruth truth = pad_truth;
      truth.t = static_cast<double>(k) * tick_s;
      const double t_pad = static_cast<double>(k - pad_ticks) * tick_s;
      const fw::Outputs out = ControlTick(truth.t, LoopDelay(), t_pad, truth, 0.0, 0.0);
      Judge(out, t_pad);
      Command(out, t_pad);
    }
    if (opt.test.free_start) {
      RigidState s;
      s.q_WB = q_start;
      s.v_W = s.q_WB * Eigen::Vector3d(0.0, 0.0, opt.test.free_start->speed_mps);
      s.p_W = Eigen::Vector3d(0.0, 0.0, 20.0);
      sim.SetFreeFlightState(s);
    }

    const double t_fc0 = static_cast<double>(pad_ticks) * tick_s;
    bool finite = true;
    while (true) {
      const double t = sim.time();
      const ImuTruth truth{t_fc0 + t, sim.specific_force_B(), sim.w_B(), sim.q_WB(), sim.thrust()};
      const double airspeed = AirSpeed();
      const double delay = LoopDelay();
      const fw::Outputs out = ControlTick(t_fc0 + t, delay, t, truth, sim.p_W().z(), airspeed);
      Judge(out, t);
      if (ejection_at_s >= 0.0 && t >= ejection_at_s && !drogue) {
        drogue = true;  // the plant's own event: the flight computer's pyro stays as judged
        AddEvent("EJECTION", t);
      }
      Command(out, t, t + delay);
      Accumulate(t, out);
      Record(t, out);

      if (sim.phase() == FlightPhase::kLanded) {
        // On the ground: the flight computer runs on (still rocket, no physics to step) until
        // it declares GROUND or the landing time runs out.
        const ImuTruth still{0.0, sim.q_WB().conjugate() * Eigen::Vector3d(0.0, 0.0, kG0),
                             Eigen::Vector3d::Zero(), sim.q_WB()};
        const long ground_ticks = std::lround(opt.landed_time_s / tick_s);
        for (long k = 1; k <= ground_ticks && last_state != fw::FlightState::kGround; ++k) {
          const double tk = t + static_cast<double>(k) * tick_s;
          ImuTruth at_rest = still;
          at_rest.t = t_fc0 + tk;
          const fw::Outputs o = ControlTick(t_fc0 + tk, LoopDelay(), tk, at_rest, 0.0, 0.0);
          Judge(o, tk);
        }
        break;
      }
      if (opt.stop == StopAt::kApogee && sim.events().apogee_time >= 0.0 &&
          (t >= sim.events().apogee_time + opt.apogee_grace_s ||
           (opt.end_once_judged && drogue_fire_t >= 0.0)))
        break;
      if (t >= opt.max_time_s) break;

      for (int s = 0; s < substeps; ++s) {
        const double ts = sim.time();
        wind.Step(sim.step(), std::max(sim.p_W().z(), 0.0), AirSpeed());
        gimbal.Step(sim.step(), ts);
        const std::array<double, 2> applied = AppliedGimbal();
        SimInputs in;
        in.gimbal_x_rad = applied[0];
        in.gimbal_y_rad = applied[1];
        in.wind_W = wind.wind_W();
        in.drogue = drogue;
        in.main = main;
        sim.Step(in);
        if (sim.phase() == FlightPhase::kLanded) break;
      }
      if (!Finite(sim)) {
        finite = false;
        break;
      }
    }

    const FlightEvents& ev = sim.events();
    m.finite = finite;
    m.apogee_m = ev.apogee_m;
    m.t_apogee_s = ev.apogee_time;
    m.max_speed_mps = ev.max_speed;
    m.burnout_speed_mps = ev.burnout_speed;
    m.rail_exit_speed_mps = ev.rail_exit_speed;
    m.max_mach = ev.max_mach;
    m.max_dynamic_pressure_pa = ev.max_dynamic_pressure;
    m.static_margin_liftoff_cal = vehicle.static_margin_liftoff_cal;
    m.static_margin_burnout_cal = vehicle.static_margin_burnout_cal;
    if (powered_ticks > 0) {
      m.tilt_rms_deg = std::sqrt(tilt_sq / static_cast<double>(powered_ticks));
      m.tilt_max_deg = tilt_max;
      m.gimbal_saturated_fraction =
          static_cast<double>(saturated_ticks) / static_cast<double>(powered_ticks);
      m.gimbal_saturated_time_s = static_cast<double>(saturated_ticks) * tick_s;
      m.gimbal_rate_rms_dps = std::sqrt(rate_sq / (2.0 * static_cast<double>(powered_ticks)));
    }
    m.landed = sim.phase() == FlightPhase::kLanded;
    m.no_liftoff = ev.rail_exit_time < 0.0;
    m.landing_speed_mps = ev.landing_speed;
    if (m.landed) {
      // The simulator stops the landed rocket at the interpolated touchdown point.
      m.landing_x_m = sim.p_W().x();
      m.landing_y_m = sim.p_W().y();
    }
    m.flight_time_s = sim.time();
    if (!finite) {
      m.tilt_rms_deg = m.tilt_max_deg = std::nan("");
    }

    // Pyro judgement: drogue near the true apogee, main after the drogue (and, flown to the
    // ground, at all), never on the pad.
    const double flown = sim.time();
    Deployment drogue_d = Deployment::kNotJudged;
    if (ev.apogee_time >= 0.0) {
      if (drogue_fire_t >= 0.0) {
        drogue_d = drogue_fire_t < ev.apogee_time - opt.drogue_early_s  ? Deployment::kEarly
                   : drogue_fire_t > ev.apogee_time + opt.drogue_late_s ? Deployment::kLate
                                                                        : Deployment::kOnTime;
      } else if (m.landed) {
        drogue_d = Deployment::kMissed;
      } else if (flown > ev.apogee_time + opt.drogue_late_s) {
        drogue_d = Deployment::kLate;  // not fired in its window; whether at all was not flown
      }
    } else if (drogue_fire_t >= 0.0) {
      drogue_d = Deployment::kEarly;  // fired while the rocket was still going up
    } else if (m.landed) {
      drogue_d = Deployment::kMissed;
    }
    Deployment main_d = Deployment::kNotJudged;
    if (main_fire_t >= 0.0) {
      main_d = drogue_fire_t < 0.0 || main_fire_t < drogue_fire_t ? Deployment::kEarly
               : main_fire_height_m < 0.5 * main_altitude_m && ev.apogee_m > main_altitude_m
                   ? Deployment::kLate
                   : Deployment::kOnTime;
    } else if (m.landed) {
      main_d = Deployment::kMissed;
    }
    m.drogue = drogue_d;
    m.main = main_d;
    m.pyro_on_pad = pyro_on_pad;
    m.faults = faults.draw().mask();
    bool fault = pyro_on_pad;
    if (drogue_d == Deployment::kEarly || drogue_d == Deployment::kLate ||
        drogue_d == Deployment::kMissed)
      fault = true;
    if (main_d == Deployment::kEarly) fault = true;
    if (opt.stop == StopAt::kLanding && m.landed && main_fire_t < 0.0) fault = true;
    m.pyro_fault = fault;
    if (opt.record_log) record.log = std::move(log_text);
  }
};

}  // namespace

const char* DeploymentName(Deployment d) {
  switch (d) {
    case Deployment::kNotJudged:
      return "not_judged";
    case Deployment::kOnTime:
      return "on_time";
    case Deployment::kEarly:
      return "early";
    case Deployment::kLate:
      return "late";
    case Deployment::kMissed:
      return "missed";
  }
  return "unknown";
}

double PadTime(const fw::Config& config, const Disturbances& d, const SilOptions& options) {
  if (options.pad_time_s > 0.0) return options.pad_time_s;
  const double tick = 1.0 / static_cast<double>(config.control_rate_hz);
  const double baro = d.sensors.baro_rate_hz > 0.0
                          ? static_cast<double>(config.pad_average_count) / d.sensors.baro_rate_hz
                          : 0.0;
  const double gyro = static_cast<double>(config.gyro_bias_samples) * tick;
  return std::ceil((std::max(baro, gyro) + 0.5) / tick) * tick;
}

FlightRecord FlySil(const Airframe& airframe, const fw::Config& config,
                    const Disturbances& disturbances, const SilOptions& options) {
  Vehicle vehicle = BuildVehicle(airframe, disturbances.vehicle);
  if (options.test.free_start) vehicle.ignition_time_s = -options.test.free_start->motor_time_s;
  FlightRecord record;
  if (options.record_truth) record.truth.reserve(static_cast<size_t>(options.max_time_s * 100.0));
  // The vibration figures hold at the nominal motor's average thrust.
  Disturbances d = disturbances;
  const ThrustCurve nominal(airframe.motor_data.time_s, airframe.motor_data.thrust_n);
  if (nominal.burn_time() > 0.0 && nominal.total_impulse() > 0.0) {
    d.vibration.reference_thrust_n = nominal.total_impulse() / nominal.burn_time();
  }
  const FaultWindow& reset = d.faults[FaultKind::kFcReset];
  if (reset.active && options.test.reset_at_tick < 0) {
    // fc_reset: the reset tick drawn uniformly over the flight, pad included, as `tvc-tune sim
    // --reset-trials` draws it. The flight is flown once without the reset to learn its length
    // (the same draws: identical up to the reset).
    if (options.flight_software)
      throw std::runtime_error("SIL: fc_reset needs the built-in flight computer");
    SilOptions ref = options;
    ref.record_log = ref.record_truth = false;
    Disturbances without = disturbances;
    without.faults[FaultKind::kFcReset].active = false;
    const FlightRecord first = FlySil(airframe, config, without, ref);
    const double tick = 1.0 / static_cast<double>(config.control_rate_hz);
    const long ticks = std::max<long>(
        1, std::lround((PadTime(config, d, options) + first.metrics.flight_time_s) / tick));
    SilOptions o = options;
    o.test.reset_at_tick = std::min<long>(
        ticks - 1,
        static_cast<long>(std::floor(reset.reset_fraction * static_cast<double>(ticks))));
    FlightLoop loop(airframe, config, d, o, vehicle, record);
    loop.Run();
    return record;
  }
  FlightLoop loop(airframe, config, d, options, vehicle, record);
  loop.Run();
  return record;
}

}  // namespace tvc
