// What of a flight survives a reset of the flight computer (brown-out of the processor, watchdog,
// a crash): the state, which pyros have fired, the times since launch of the launch itself, of
// burnout and of the drogue, the pad altitude, the barometer's noise measured on the pad and the
// arming. The FlightComputer saves it every tick through a FlightStore and, built again after a
// reset, resumes from it:
//   - INITIAL (a reset on the pad): a fresh start on the pad (calibration again), armed as before;
//   - ASCENT, CRUISE: the flight goes on from the saved times with the saved pad altitude; the
//     gimbal stays centred for the rest of the flight (the gyro attitude is lost, the fins fly
//     the rocket); the vertical filter restarts on the barometer (its reading variance the saved
//     noise) and decides apogee once its speed has settled, the backup timer counts from the
//     saved launch, so no pyro fires early and the drogue still does;
//   - DROGUE, MAIN: a fired channel stays fired (never fires again), the main still waits for
//     its altitude; GROUND stays GROUND.
// The saved times lag the real ones by the reset's downtime (the clock restarts): the backup
// timer fires that much later, never earlier.
//
// The record packs into four 32-bit words with a check byte: on the Teensy 4.1 the i.MX RT1062's
// SNVS_LPGPR0..3 (kept across resets while the SNVS domain has power: VBAT or 3.3 V), in the SIL
// an in-memory store that outlives the FlightComputer.
#pragma once

#include <cstdint>

#include "tvc/fw/hal.hpp"

namespace tvc::fw {

inline constexpr uint32_t kNoTime = 0xFFFFu;  // a time not reached (16-bit centiseconds)

struct PersistedFlight {
  FlightState state = FlightState::kInitial;
  bool armed = false;
  bool drogue_fired = false;
  bool main_fired = false;
  uint32_t since_launch_ms = 0;   // at the last saved tick (kept to 24 bits: 4.6 h)
  uint32_t burnout_cs = kNoTime;  // centiseconds after launch
  uint32_t drogue_cs = kNoTime;
  float pad_altitude_m = 0.0f;
  // The barometer's noise measured on the pad (the vertical filter's reading variance), kept
  // in 0.1 m steps rounded up, at most 25.5 m.
  float baro_sigma_m = 0.0f;
};

inline constexpr int kPersistWords = 4;
void PackFlight(const PersistedFlight& p, uint32_t words[kPersistWords]);
// False (and p untouched) for words that are not a record: never written, cleared, corrupt.
bool UnpackFlight(const uint32_t words[kPersistWords], PersistedFlight* p);

class FlightStore {
 public:
  virtual bool Load(uint32_t words[kPersistWords]) = 0;  // false: nothing stored
  virtual void Save(const uint32_t words[kPersistWords]) = 0;

 protected:
  FlightStore() = default;
  FlightStore(const FlightStore&) = default;
  FlightStore& operator=(const FlightStore&) = default;
  ~FlightStore() = default;
};

// The SIL's (and the tests') store: four words in memory.
class MemoryFlightStore final : public FlightStore {
 public:
  bool Load(uint32_t words[kPersistWords]) override {
    for (int i = 0; i < kPersistWords; ++i) words[i] = words_[i];
    return saved_;
  }
  void Save(const uint32_t words[kPersistWords]) override {
    for (int i = 0; i < kPersistWords; ++i) words_[i] = words[i];
    saved_ = true;
  }
  void Clear() { saved_ = false; }

 private:
  uint32_t words_[kPersistWords] = {};
  bool saved_ = false;
};

}  // namespace tvc::fw
