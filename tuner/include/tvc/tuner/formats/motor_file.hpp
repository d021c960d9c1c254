// Reading motor files from disk: RASP .eng (one motor or many, core/include/tvc/core/rasp.hpp)
// and RockSim .rse (XML, with the motor's mass and centre of mass against time).
//
// A motor is named FILE or FILE:DESIGNATION (or FILE:MAKER:DESIGNATION when a designation appears
// under more than one maker): a file that holds several motors needs the designation, e.g.
// RASAero_Motors.eng:G80T. Designations and makers match without regard to case.
//
// .rse (RockSim engine database): <engine-database><engine-list><engine code= mfg= dia= (mm)
// len= (mm) initWt= (g) propWt= (g) delays= ...><data><eng-data t= (s) f= (N) m= (g, the motor's
// mass) cg= (mm from the motor's forward end)/>...</data></engine></engine-list></engine-database>.
// The motor's centre of mass at t = 0 becomes MotorData::cg_from_nozzle_m (length - cg).
//
// .csv (a thrust curve as RocketPy's SolidMotor and GenericMotor take one, and as teams record
// them on a test stand): "time_s,thrust_N" rows (comma, semicolon or tab separated; an optional
// header line of names first; '#' comments and blank lines skipped), time from >= 0 strictly
// increasing, thrust >= 0. The file states no masses: the airframe's [motor] keys give them
// (propellant_mass_kg, dry_mass_kg, length_m, casing_radius_m, burn_time_s; ThrustCsvMotor).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tvc/core/params.hpp"
#include "tvc/core/rasp.hpp"

namespace tvc::tuner {

// Reads and parses `spec` (FILE[:DESIGNATION]). Throws std::runtime_error("<path>[:<line>]: ...")
// when the file cannot be read, is empty, is malformed, holds no motor of that designation, or
// holds several motors and none was named.
MotorData LoadMotorFile(const std::filesystem::path& spec);

// The same, also returning the file's bytes (for content hashes; the designation is appended).
MotorData LoadMotorFile(const std::filesystem::path& spec, std::string& bytes);

// A thrust-curve CSV (above): the curve only (designation: the file's stem; no masses, length or
// diameter). A first point after t = 0 gets a (0, 0) point before it, as a RASP file does.
// Errors name `source` and the line.
MotorData ParseThrustCsv(const std::string& text, const std::string& source);

// True for a path the motor reader takes as a thrust-curve CSV (extension .csv, any case).
bool IsThrustCsv(const std::filesystem::path& path);

// What the airframe states about a thrust-curve CSV motor (its file has only the curve).
struct ThrustCsvFigures {
  double propellant_mass_kg = 0.0;  // > 0
  double dry_mass_kg = 0.0;         // >= 0 (0: the casing is in the rocket's mass)
  double length_m = 0.0;            // > 0
  double diameter_m = 0.0;          // > 0
  // The end of the burn: the curve is cut there (the thrust interpolated at burn_time_s, none
  // after), as RocketPy's burn_time crops its thrust source; must lie in (0, the last point].
  std::optional<double> burn_time_s;
};

// The CSV's curve with the stated figures filled in (and cut at burn_time_s). Throws
// std::runtime_error naming the motor's source for a figure out of range.
MotorData ThrustCsvMotor(MotorData curve, const ThrustCsvFigures& figures);

// Every motor of a .rse text. Errors name `source` and the line.
std::vector<MotorData> ParseRse(const std::string& text, const std::string& source);

// Every motor in a motor file (.eng or .rse by extension). A RASP library is read as found: a
// malformed motor is left out (into `skipped`, when given) and the others are kept.
std::vector<MotorData> LoadAllMotors(const std::filesystem::path& path,
                                     std::vector<RaspSkipped>* skipped = nullptr);

// The designation without a delay suffix, as OpenRocket names motors: a trailing '-' and digits
// or "P" ("B6-0" is "B6", "C6-P" "C6"; "H128W-14A" stays).
std::string WithoutDelaySuffix(const std::string& designation);

// Two designations name the same motor: equal but for case, or but for a delay suffix ("B6-0"
// and "B6", "C6-P" and "C6").
bool SameDesignation(const std::string& a, const std::string& b);

}  // namespace tvc::tuner
