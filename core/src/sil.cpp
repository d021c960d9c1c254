#include "tvc/core/sil.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "deployment_judge.hpp"
#include "firmware_imu.hpp"
#include "sil_metrics.hpp"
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

bool Finite(const RocketSim& sim) {
  return sim.p_W().allFinite() && sim.v_W().allFinite() && sim.w_B().allFinite() &&
         sim.q_WB().coeffs().allFinite();
}

// Everything one flight keeps while it runs: the world, the flight computer, the parachutes
// and the flight's log, with the metrics it accumulates and the deployment judge beside them.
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
  Rng roll_rng;                // the motor's roll-torque noise (Disturbances::roll_torque_key)
  double roll_noise_rms_nm;    // 0: none
  double roll_noise_nm = 0.0;  // this tick's
  const fw::Config& config;
  fw::MemoryFlightStore store;  // outlives every FlightComputer of the flight
  fw::FlightComputer fc;
  FlightRecord& record;
  std::string log_text;
  StringSink sink;
  FaultInjector faults;
  bool use_sink;         // a log to record, or an SD failure to inject
  double ejection_at_s;  // the motor's ejection charge (sim time), or -1

  double tick_s;
  double pad_time_s;
  int substeps;
  SilMetrics metrics;
  DeploymentJudge judge;
  // SilOptions::margin.extra_delay_s: the nozzle angles of the last steps, a ring buffer.
  std::vector<std::array<double, 2>> delay_line;
  size_t delay_next = 0;
  bool drogue = false;  // the parachutes out
  bool main = false;
  fw::FlightState last_state = fw::FlightState::kInitial;
  long fc_tick = 0;           // the flight computer's control ticks so far (pad included)
  long down_until_tick = -1;  // reset: no Update before this tick
  bool reset_event = false;
  fw::Outputs held{};

  FlightLoop(const Airframe& a, const fw::Config& config_in, const Disturbances& d,
             const SilOptions& o, const Vehicle& v, FlightRecord& r)
      : opt(o),
        vehicle(v),
        sim(v, o.step_s),
        wind(MakeWindField(d, a.site.elevation_m)),
        imu(MakeImu(d)),
        baro(MakeBarometer(d, a.site.elevation_m)),
        gimbal(MakeGimbalActuator(a.gimbal, d)),
        loop_rng(Rng::FromKey(d.loop_key)),
        loop_jitter_s(d.loop_jitter_s),
        roll_rng(Rng::FromKey(d.roll_torque_key)),
        roll_noise_rms_nm(d.motor_roll_noise_nm),
        config(config_in),
        fc(config_in, &store),
        record(r),
        sink(log_text, o.record_log),
        faults(d.faults),
        use_sink(o.record_log || d.faults[FaultKind::kSdFailure].active),
        ejection_at_s(d.ejection_delay_s ? v.ignition_time_s + v.burn_time + *d.ejection_delay_s
                                         : -1.0),
        tick_s(1.0 / static_cast<double>(config_in.control_rate_hz)),
        pad_time_s(PadTime(config_in, d, o)),
        substeps(PhysicsStepsPerTick(sim.step(), tick_s)),
        metrics(tick_s, v.ignition_time_s + v.burn_time, o.loss_of_control_tilt_deg),
        judge(o.drogue_early_s, o.drogue_late_s, a.recovery.main_altitude_m) {
    fc.SetArmed(true);  // the SIL flies armed; a reset keeps it (the saved flight)
    if (substeps < 1)
      throw std::runtime_error("SIL: the physics step must divide the control tick");
    const SilMarginHooks& mh = o.margin;
    if (!(mh.extra_delay_s >= 0.0 && mh.extra_delay_s <= 1.0) || !std::isfinite(mh.command_gain))
      throw std::runtime_error("SIL: extra_delay_s must lie in [0, 1] s, command_gain be finite");
    const long delay_steps = std::lround(mh.extra_delay_s / sim.step());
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

  // SilTestHooks::reset_at_tick: the flight computer goes down at `tick` and is built again
  // (from the saved flight) when it comes back. False while it is down.
  bool Up(long tick) {
    if (tick == opt.test.reset_at_tick) {
      down_until_tick = tick + std::lround(opt.test.reset_down_s / tick_s);
      held.pyro_drogue = held.pyro_main = false;  // the gates drop with the processor
      reset_event = true;
    }
    if (tick < down_until_tick) return false;  // the sensors run on; nobody reads them
    if (tick == down_until_tick) {
      fc = fw::FlightComputer(config, &store);
      sink.skip_header = true;
    }
    return true;
  }

  // One control tick due at flight-computer time t_fc, starting `delay` late (it reads the sensors
  // then, and its command leaves then); `truth` is the world at t_fc; t is the flight time (from
  // the igniter command) the faults are timed by. The faults act between the models and the
  // flight computer; a skipped tick (loop overrun) leaves the outputs as they were.
  fw::Outputs ControlTick(double t_fc, double delay, double t, const ImuTruth& truth, double height,
                          double airspeed) {
    const double t_read = t_fc + delay;
    const ImuReading imu_r = imu.Sample(truth, t_read);
    const BaroReading baro_r = baro.Sample(t_read, height, airspeed);
    if (!Up(fc_tick++)) return held;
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

  // The tick's events (a reset, a state change, a pyro firing), the pyros to the judge, and the
  // parachutes out once their pyro fires off the pad.
  void Observe(const fw::Outputs& out, double t) {
    if (reset_event) {
      AddEvent("RESET", t);
      reset_event = false;
    }
    if (out.state != last_state) {
      AddEvent(fw::StateName(out.state), t);
      last_state = out.state;
    }
    const bool on_pad = sim.phase() == FlightPhase::kPad;
    const DeploymentJudge::Fired fired =
        judge.See(out.pyro_drogue, out.pyro_main, t, sim.p_W().z(), on_pad);
    if (fired.drogue) AddEvent("PYRO_DROGUE", t);
    if (fired.main) AddEvent("PYRO_MAIN", t);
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

  // The attitude the flight starts at: the pad's, or a free start's (SilTestHooks::free_start),
  // which sits on the pad at it, so that the IMU's fusion has converged on it when it begins.
  Eigen::Quaterniond StartAttitude() {
    if (!opt.test.free_start) return sim.q_WB();
    const SilTestHooks::FreeStart& fs = *opt.test.free_start;
    const Eigen::Quaterniond q_start =
        TiltedAttitude(fs.tilt_rad, fs.tilt_azimuth_rad) *
        Eigen::Quaterniond(Eigen::AngleAxisd(fs.roll_rad, Eigen::Vector3d::UnitZ()));
    sim.SetInitialAttitude(q_start);
    return q_start;
  }

  long PadTicks() const { return std::lround(pad_time_s / tick_s); }

  // The pad: the flight computer calibrates while the rocket sits still (no physics to step).
  void RunPad() {
    const Eigen::Quaterniond q_pad = sim.q_WB();
    const ImuTruth pad_truth{0.0, q_pad.conjugate() * Eigen::Vector3d(0.0, 0.0, kG0),
                             Eigen::Vector3d::Zero(), q_pad};
    const long pad_ticks = PadTicks();
    for (long k = 0; k < pad_ticks; ++k) {
      ImuTruth truth = pad_truth;
      truth.t = static_cast<double>(k) * tick_s;
      const double t_pad = static_cast<double>(k - pad_ticks) * tick_s;
      const fw::Outputs out = ControlTick(truth.t, LoopDelay(), t_pad, truth, 0.0, 0.0);
      Observe(out, t_pad);
      Command(out, t_pad);
    }
  }

  // A free start leaves the pad in free flight at its speed along the body axis.
  void StartFree(const Eigen::Quaterniond& q_start) {
    RigidState s;
    s.q_WB = q_start;
    s.v_W = s.q_WB * Eigen::Vector3d(0.0, 0.0, opt.test.free_start->speed_mps);
    s.p_W = Eigen::Vector3d(0.0, 0.0, 20.0);
    sim.SetFreeFlightState(s);
  }

  // One control tick of the flight at flight time t (t_fc0: the flight computer's clock at the
  // igniter command).
  void FlightTick(double t_fc0, double t) {
    const ImuTruth truth{t_fc0 + t, sim.specific_force_B(), sim.w_B(), sim.q_WB(), sim.thrust()};
    const double airspeed = AirSpeed();
    const double delay = LoopDelay();
    const fw::Outputs out = ControlTick(t_fc0 + t, delay, t, truth, sim.p_W().z(), airspeed);
    Observe(out, t);
    if (ejection_at_s >= 0.0 && t >= ejection_at_s && !drogue) {
      drogue = true;  // the plant's own event: the flight computer's pyro stays as judged
      AddEvent("EJECTION", t);
    }
    Command(out, t, t + delay);
    // The motor's roll-torque noise, held over the tick.
    if (roll_noise_rms_nm > 0.0) roll_noise_nm = roll_noise_rms_nm * roll_rng.Normal();
    metrics.AddTick(t, sim, gimbal.saturated(), {out.gimbal_x_rad, out.gimbal_y_rad});
    Record(t, out);
  }

  // On the ground after touchdown at t: the flight computer runs on (still rocket, no physics to
  // step) until it declares GROUND or the landing time runs out.
  void RunGround(double t_fc0, double t) {
    const ImuTruth still{0.0, sim.q_WB().conjugate() * Eigen::Vector3d(0.0, 0.0, kG0),
                         Eigen::Vector3d::Zero(), sim.q_WB()};
    const long ground_ticks = std::lround(opt.landed_time_s / tick_s);
    for (long k = 1; k <= ground_ticks && last_state != fw::FlightState::kGround; ++k) {
      const double tk = t + static_cast<double>(k) * tick_s;
      ImuTruth at_rest = still;
      at_rest.t = t_fc0 + tk;
      const fw::Outputs o = ControlTick(t_fc0 + tk, LoopDelay(), tk, at_rest, 0.0, 0.0);
      Observe(o, tk);
    }
  }

  // Whether a flight not yet landed ends at flight time t.
  bool Ends(double t) const {
    const FlightEvents& ev = sim.events();
    if (opt.stop == StopAt::kApogee && ev.apogee_time >= 0.0 &&
        (t >= ev.apogee_time + opt.apogee_grace_s || (opt.end_once_judged && judge.drogue_fired())))
      return true;
    return t >= opt.max_time_s;
  }

  // The physics to the next control tick, the actuator, wind and turbulence stepping with it.
  void StepPhysics() {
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
      in.motor_roll_noise_nm = roll_noise_nm;
      sim.Step(in);
      if (sim.phase() == FlightPhase::kLanded) break;
    }
  }

  // The flight from the igniter command to its end; false when a state stopped being finite.
  bool RunFlight(double t_fc0) {
    while (true) {
      const double t = sim.time();
      FlightTick(t_fc0, t);
      if (sim.phase() == FlightPhase::kLanded) {
        RunGround(t_fc0, t);
        return true;
      }
      if (Ends(t)) return true;
      StepPhysics();
      if (!Finite(sim)) return false;
    }
  }

  void Run() {
    const Eigen::Quaterniond q_start = StartAttitude();
    RunPad();
    if (opt.test.free_start) StartFree(q_start);
    const bool finite = RunFlight(static_cast<double>(PadTicks()) * tick_s);
    FlightMetrics& m = record.metrics;
    metrics.Finish(sim, vehicle, finite, m);
    judge.Grade(sim.events(), sim.time(), opt.stop, m);
    m.faults = faults.draw().mask();
    if (opt.record_log) record.log = std::move(log_text);
  }
};

}  // namespace

double PadTime(const fw::Config& config, const Disturbances& d, const SilOptions& options) {
  if (options.pad_time_s > 0.0) return options.pad_time_s;
  const double tick = 1.0 / static_cast<double>(config.control_rate_hz);
  const double baro = d.sensors.baro_rate_hz > 0.0
                          ? static_cast<double>(config.pad_average_count) / d.sensors.baro_rate_hz
                          : 0.0;
  const double gyro = static_cast<double>(config.gyro_bias_samples) * tick;
  return std::ceil((std::max(baro, gyro) + 0.5) / tick) * tick;
}

namespace {

// fc_reset: the reset tick drawn uniformly over the flight, pad included, as `tvc-tune sim
// --reset-trials` draws it. The flight is flown once without the reset to learn its length (the
// same draws: identical up to the reset). `d` is the flight's draw as flown, `disturbances` as
// given.
long DrawnResetTick(const Airframe& airframe, const fw::Config& config,
                    const Disturbances& disturbances, const Disturbances& d,
                    const SilOptions& options) {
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
  const double fraction = d.faults[FaultKind::kFcReset].reset_fraction;
  return std::min<long>(ticks - 1,
                        static_cast<long>(std::floor(fraction * static_cast<double>(ticks))));
}

}  // namespace

FlightRecord FlySil(const Airframe& airframe, const fw::Config& config,
                    const Disturbances& disturbances, const SilOptions& options) {
  Vehicle vehicle = BuildVehicle(airframe, disturbances.vehicle);
  vehicle.atmosphere = disturbances.atmosphere;
  if (options.test.free_start) vehicle.ignition_time_s = -options.test.free_start->motor_time_s;
  FlightRecord record;
  if (options.record_truth) record.truth.reserve(static_cast<size_t>(options.max_time_s * 100.0));
  // The vibration figures hold at the nominal motor's average thrust.
  Disturbances d = disturbances;
  const ThrustCurve nominal(airframe.motor_data.time_s, airframe.motor_data.thrust_n);
  if (nominal.burn_time() > 0.0 && nominal.total_impulse() > 0.0) {
    d.vibration.reference_thrust_n = nominal.total_impulse() / nominal.burn_time();
  }
  const SilOptions* flown = &options;
  SilOptions with_reset;
  if (d.faults[FaultKind::kFcReset].active && options.test.reset_at_tick < 0) {
    with_reset = options;
    with_reset.test.reset_at_tick = DrawnResetTick(airframe, config, disturbances, d, options);
    flown = &with_reset;
  }
  FlightLoop loop(airframe, config, d, *flown, vehicle, record);
  loop.Run();
  return record;
}

}  // namespace tvc
