// tvc-tune import-ork: an OpenRocket design to an airframe file (and a simulation's launch
// conditions to a scenario file); see ork_import.hpp.
#include <fmt/format.h>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/cli/commands.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

namespace tvc::tuner {

int RunImportOrk(const ImportOrkArgs& args) {
  ImportOptions options;
  options.simulation = args.simulation;
  options.motors = args.motors;
  options.out = args.out;
  const ImportResult r = ImportOrk(args.ork, options);
  if (args.scenario_out && r.scenario_toml.empty()) {
    throw std::runtime_error(args.ork.string() +
                             ": the design stores no simulation, so no "
                             "launch conditions for --scenario-out");
  }
  // Everything is in memory: both files are published together, or neither.
  OutputFiles out;
  out.Add(args.out, r.airframe_toml);
  if (!r.motor_file_text.empty()) out.Add(r.motor_file_path, r.motor_file_text);
  if (args.scenario_out) out.Add(*args.scenario_out, r.scenario_toml);
  if (!out.Commit()) return 130;
  if (!args.quiet) {
    fmt::print("{}: rocket without motor {:.4f} kg, CG {:.4f} m, inertia {:.5f} / {:.6f} kg m^2\n",
               args.out.string(), r.airframe.mass.mass_kg, r.airframe.mass.cg_m,
               r.airframe.mass.inertia_transverse_kgm2, r.airframe.mass.inertia_axial_kgm2);
    for (std::size_t i = 0; i < r.simulations.size(); ++i) {
      const OrkSimulation& s = r.simulations[i];
      fmt::print(
          "  simulation {} \"{}\": {}, rod {} m, wind {} m/s from {} deg; OpenRocket "
          "apogee {} m at {} s\n",
          i + 1, s.name, s.motors.empty() ? "no motor" : s.motors, FormatDouble(s.rod_length_m),
          FormatDouble(s.wind_speed_mps), FormatDouble(s.wind_direction_deg),
          s.apogee_m ? FormatDouble(*s.apogee_m) : "-",
          s.time_to_apogee_s ? FormatDouble(*s.time_to_apogee_s) : "-");
    }
    for (const auto& u : r.unmapped) fmt::print("  not mapped: {}\n", u);
    for (const auto& n : r.notes) fmt::print("  note: {}\n", n);
  }
  return 0;
}

}  // namespace tvc::tuner
