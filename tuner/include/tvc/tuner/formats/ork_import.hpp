// OpenRocket design import (`tvc-tune import-ork`): an .ork file (a zip holding rocket.ork, XML;
// OpenRocket 15 to 24 write format versions 1.0 to 1.10) to an airframe TOML file and, per stored
// simulation, a scenario TOML file with its launch conditions.
//
// Mapped: the nose cone (shape, parameter, length, base radius), body tubes and transitions into
// the body profile (diameter changes become [[transitions]]), trapezoidal, elliptical and freeform
// fin sets, launch lugs and rail buttons; the mass, centre of mass and both moments of inertia of
// every component (tubes, nose shell and shoulder, fins with tabs, inner tubes, couplers, rings,
// bulkheads, engine blocks, parachutes with their lines, shock cords, streamers, mass components)
// from its material and size, with mass and CG overrides (of a component or of its subtree);
// the motor mount (the nozzle exit at the inner tube's aft end plus the overhang) and the motor of
// each configuration (maker and designation, looked up in a motor file); parachutes (C_d S, the
// deployment: apogee or altitude); the launch conditions of each simulation (rod length and angle,
// average wind speed and direction, site altitude) and its stored results (apogee, time to
// apogee, maximum speed, rod-exit speed).
// Clusters and motors lit after launch (in one mount or several) are flown as one motor, their
// summed curve (ImportResult::motor_file_text); a parachute opened by the motor's ejection charge
// sets the scenario's recovery.ejection_delay_s. What would fly a different rocket is refused
// (pods, tube fins, staging, ignition at another event). Everything else is listed in
// ImportResult::unmapped with the component's name (never dropped silently): cant, fillets,
// C_d overrides, a deployment delay, turbulence intensity, non-conical transition shapes,
// OpenRocket's simulation extensions, ...
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/core/rasp.hpp"

namespace tvc::tuner {

struct OrkSimulation {
  std::string name;
  std::string config_id;
  std::string motor_maker, motor_designation;  // the first mount's motor
  std::string motors;  // every motor flown, e.g. "4 x Estes A8" or "AeroTech K550W + 3 x ..."
  double motor_diameter_m = 0.0, motor_length_m = 0.0;
  double rod_length_m = 0.0;
  double rod_angle_deg = 0.0;
  double rod_direction_deg = 0.0;
  double wind_speed_mps = 0.0;
  double wind_direction_deg = 0.0;  // blows from, clockwise from North
  double wind_turbulence = 0.0;     // OpenRocket's turbulence intensity (sigma / mean)
  double site_altitude_m = 0.0;
  std::vector<std::string> extensions;  // OpenRocket simulation extensions (not flown here)
  // OpenRocket's stored results (absent when the simulation was never run).
  std::optional<double> apogee_m, time_to_apogee_s, max_speed_mps, rod_exit_speed_mps;
};

// A multi-motor file, read: the motors and the entries it skipped (LoadAllMotors).
struct MotorLibrary {
  std::vector<MotorData> motors;
  std::vector<RaspSkipped> skipped;
};

struct ImportOptions {
  int simulation = 1;  // which stored simulation's motor and launch rod to write (from 1)
  std::optional<std::filesystem::path> motors;  // motor file to look the motor up in
  std::filesystem::path out;                    // where the airframe will be written
  // `motors` already read, for a caller that imports many designs (null: read when needed).
  const MotorLibrary* library = nullptr;
};

struct ImportResult {
  std::string airframe_toml;
  std::string scenario_toml;  // the chosen simulation's launch conditions
  // Several motors (a cluster, or motors lit at different times) are flown as one: their summed
  // curve, a RASP file to write at motor_file_path (beside the airframe, which names it).
  std::string motor_file_text;
  std::filesystem::path motor_file_path;
  std::vector<std::string> unmapped;
  std::vector<std::string> notes;  // what was approximated, how the motor was matched
  std::vector<OrkSimulation> simulations;
  // What airframe_toml holds (airframe_writer.hpp): the rocket without motor, its profile, fins
  // and motor mount; the drag estimate, the motor's figures and the provenance are the loader's.
  Airframe airframe;
};

// Throws std::runtime_error("<file>: ...") on a file that is not an OpenRocket design.
ImportResult ImportOrk(const std::filesystem::path& ork, const ImportOptions& options);

// The same from the file's bytes in memory; `name` stands for the file in messages.
ImportResult ImportOrkBytes(const std::string& bytes, const std::string& name,
                            const ImportOptions& options);

// The XML document inside an .ork (unzipped; a plain XML file is returned as it is).
std::string ReadOrkXml(const std::filesystem::path& ork);

}  // namespace tvc::tuner
