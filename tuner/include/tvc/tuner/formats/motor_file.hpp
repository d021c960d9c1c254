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
#pragma once

#include <filesystem>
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
