// OpenRocket import: the airframe and scenario files written from what was read.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "ork_importer.hpp"
#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/formats/enum_names.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner::ork {

std::string Importer::Toml() {
  const OrkSimulation* sim = nullptr;
  if (!result_.simulations.empty()) {
    if (opt_.simulation < 1 || opt_.simulation > static_cast<int>(result_.simulations.size())) {
      Fail("--simulation " + std::to_string(opt_.simulation) + ": the design stores " +
           std::to_string(result_.simulations.size()) + " simulations");
    }
    sim = &result_.simulations[opt_.simulation - 1];
  } else if (opt_.simulation != 1) {
    Fail("--simulation " + std::to_string(opt_.simulation) + ": the design stores none");
  }
  OrkSimulation none;
  if (sim == nullptr) {
    Unmapped(
        "the design stores no simulation: rail length 1 m, motor of the default configuration");
    none.rod_length_m = 1.0;
    none.config_id = default_config_;
    for (const MotorUse& u : UsesOf(default_config_)) {
      none.motor_maker = u.motor.maker;
      none.motor_designation = u.motor.designation;
      break;
    }
    sim = &none;
  }
  if (mounts_.empty())
    Fail("no motor mount (an inner tube or body tube with a motor) in the design");
  if (dry_.m <= 0.0) Fail("the design's components add up to no mass");
  const std::vector<MotorUse> uses = UsesOf(sim->config_id);
  double nozzle_x = mounts_.front().nozzle_x, motor_len = 0.1;
  std::optional<double> motor_cg, casing_radius;
  std::string motor_file;
  const auto delay_of = [](const MountMotor& m) -> std::optional<double> {
    char* end = nullptr;
    const double d = std::strtod(m.delay.c_str(), &end);
    if (m.delay.empty() || *end != '\0' || !(d >= 0.0 && d <= 60.0)) return std::nullopt;
    return d;  // "none" or "P": a plugged motor, no ejection charge
  };
  if (uses.size() == 1 && uses[0].mount->count == 1 && uses[0].ignition_s == 0.0) {
    nozzle_x = uses[0].mount->nozzle_x;
    if (uses[0].motor.length > 0.0) motor_len = uses[0].motor.length;
    if (const MotorData* m = FindMotor(uses[0].motor)) motor_file = SpecOf(*m);
    ejection_delay_s_ = delay_of(uses[0].motor);
  } else if (!uses.empty()) {
    double cg = 0.0, radius = 0.0;
    std::vector<const MotorData*> found;
    result_.motor_file_text = Composite(uses, nozzle_x, motor_len, cg, radius, found);
    casing_radius = radius;
    result_.motor_file_path = opt_.out.parent_path() / (opt_.out.stem().string() + "_motors.eng");
    motor_file = result_.motor_file_path.filename().string();
    motor_cg = cg;
    // The first ejection charge, after the summed curve's end.
    double burnout = 0.0;
    std::optional<double> first;
    for (std::size_t k = 0; k < uses.size(); ++k) {
      const MotorUse& u = uses[k];
      const MotorData* m = found[k];
      burnout = std::max(burnout, u.ignition_s + m->time_s.back());
      if (const auto d = delay_of(u.motor)) {
        const double at = u.ignition_s + m->time_s.back() + *d;
        first = first ? std::min(*first, at) : at;
      }
    }
    if (first) ejection_delay_s_ = std::max(0.0, *first - burnout);
  } else {
    Unmapped("motor configuration " + sim->config_id + ": no motor in any mount");
  }
  for (const std::string& x : sim->extensions) {
    Unmapped("simulation \"" + sim->name + "\": OpenRocket's simulation extension " + x +
             " (not flown here" + (x == "AirStart" ? ": it starts the flight aloft" : "") + ")");
  }
  if (ejection_deploy_ && !ejection_delay_s_) {
    Unmapped(
        "a parachute deployed by the ejection charge of a motor without one (plugged): "
        "opened by the flight computer at apogee");
  }

  std::string t;
  t += fmt::format("# Imported from {} by tvc-tune import-ork ({}).\n", file_,
                   sim == &none ? "no stored simulation" : "simulation \"" + sim->name + "\"");
  t += "# Stations from the nose tip, SI units. Keys are documented in docs/FORMATS.md (Airframe "
       "file).\n";
  for (const auto& u : result_.unmapped) t += "# not mapped: " + u + "\n";
  for (const auto& n : result_.notes) t += "# note: " + n + "\n";
  t += fmt::format("name = \"{}\"\n\n", name_);
  t += fmt::format("[body]\ndiameter_m = {}\nlength_m = {}\n\n", F(2 * nose_r_), F(length_));
  t += fmt::format(
      "[mass]            # rocket without motor, from the components' materials and overrides\n"
      "mass_kg = {}\ncg_m = {}\ninertia_transverse_kgm2 = {}\ninertia_axial_kgm2 = {}\n\n",
      F(dry_.m), F(dry_.cg), F(dry_.it), F(dry_.ia));
  t += fmt::format("[nose]\nshape = \"{}\"\nlength_m = {}\n", tuner::Name(nose_shape_), F(nose_len_));
  if (nose_param_given_) t += fmt::format("shape_parameter = {}\n", F(nose_param_));
  t += "\n";
  for (const Tr& tr : transitions_) {
    t += fmt::format("[[transitions]]\nposition_m = {}\nlength_m = {}\naft_diameter_m = {}\n\n",
                     F(tr.x), F(tr.len), F(tr.aft_d));
  }
  const double roughness = default_roughness_.value_or(60e-6);  // the nose's finish
  if (fins_.empty()) t += "[fins]\ncount = 0\n\n";
  for (const FinSet& f : fins_) {
    t += fmt::format("[[fins]]             # \"{}\"\ncount = {}\nshape = \"{}\"\nposition_m = {}\n",
                     f.name, f.count, tuner::Name(f.shape), F(f.x));
    if (f.shape == FinShape::kFreeform) {
      t += "points = [";
      for (std::size_t i = 0; i < f.points.size(); ++i) {
        t += fmt::format("{}[{}, {}]", i ? ", " : "", F(f.points[i][0]), F(f.points[i][1]));
      }
      t += "]\n";
    } else {
      t += fmt::format("root_chord_m = {}\nspan_m = {}\n", F(f.root), F(f.span));
      if (f.shape == FinShape::kTrapezoidal) {
        t += fmt::format("tip_chord_m = {}\nsweep_m = {}\n", F(f.tip), F(f.sweep));
      }
    }
    t += fmt::format("thickness_m = {}\ncross_section = \"{}\"\n", F(f.thickness),
                     tuner::Name(f.cross_section));
    if (f.roughness != roughness) t += fmt::format("surface_roughness_m = {}\n", F(f.roughness));
    if (f.cd) t += fmt::format("cd = {}   # stated in the design\n", F(*f.cd));
    if (f.cant != 0.0) t += fmt::format("cant_deg = {}\n", F(f.cant));
    t += "\n";
  }
  for (const Protuberance& q : protuberances_) {
    if (q.button) {
      t += fmt::format(
          "[[rail_buttons]]\ncount = {}\nposition_m = {}\nseparation_m = {}\nouter_diameter_m = "
          "{}\ninner_diameter_m = {}\nheight_m = {}\ninner_height_m = {}\n",
          q.count, F(q.x), F(q.sep), F(q.od), F(q.id), F(q.height), F(q.inner_height));
    } else {
      t += fmt::format(
          "[[launch_lugs]]\ncount = {}\nposition_m = {}\nlength_m = {}\nouter_diameter_m = {}\n"
          "inner_diameter_m = {}\n",
          q.count, F(q.x), F(q.len), F(q.od), F(q.id));
      if (q.roughness != roughness) t += fmt::format("surface_roughness_m = {}\n", F(q.roughness));
    }
    if (q.cd) t += fmt::format("cd = {}   # stated in the design, each\n", F(*q.cd));
    t += "\n";
  }
  // Finishes and stated C_d that differ from the nose's finish, stretch by stretch.
  for (const Section& b : sections_) {
    if (b.roughness == roughness && !b.cd) continue;
    t += fmt::format("[[body_sections]]\nfrom_m = {}\nto_m = {}\n", F(b.from), F(b.to));
    if (b.roughness != roughness) t += fmt::format("surface_roughness_m = {}\n", F(b.roughness));
    if (b.cd) t += fmt::format("cd = {}   # stated in the design\n", F(*b.cd));
    t += "\n";
  }
  t += "[aero]               # C_d(Mach) from the geometry (no aero.cd)\n";
  t += fmt::format("surface_roughness_m = {}\n", F(roughness));
  if (cd_added_ > 0.0) {
    t += fmt::format("cd_added = {}   # the stage's or rocket's stated C_d\n", F(cd_added_));
  }
  if (max_r_ > nose_r_ + 1e-9) {
    t += fmt::format("reference_area_m2 = {}  # the widest body section, as OpenRocket\n",
                     F(kPi * max_r_ * max_r_));
  }
  t += "\n[motor]\n";
  if (!motor_file.empty()) {
    t += fmt::format("file = \"{}\"\n", motor_file);
  } else {
    t += fmt::format("# file = ... ({} {} not found: give --motor at run time)\n", sim->motor_maker,
                     sim->motor_designation);
  }
  t += fmt::format("position_m = {}   # nozzle exit: the mount's aft end plus its overhang\n",
                   F(nozzle_x));
  if (motor_cg) {
    t += fmt::format("cg_from_nozzle_m = {}   # the loaded motors' centre of mass\n", F(*motor_cg));
  }
  if (casing_radius) {
    t += fmt::format(
        "casing_radius_m = {}   # one casing with the motors' roll inertia (radius and offset)\n",
        F(*casing_radius));
  }
  t += "\n";
  const double pivot = std::max(nozzle_x - 0.25 * motor_len, dry_.cg + 0.01);
  t += fmt::format(
      "[gimbal]             # the design has none; for passive flights (--control off)\n"
      "pivot_m = {}\nmax_angle_deg = 5.0\n\n",
      F(pivot));
  t += fmt::format("[rail]\nlength_m = {}\n\n", F(sim->rod_length_m));
  const double drogue = drogue_cds_;
  const double main = main_cds_ > 0.0 ? main_cds_ : drogue_cds_;
  const double main_alt = main_cds_ > 0.0 ? main_altitude_ : 0.0;
  if (drogue <= 0.0 && main <= 0.0) Unmapped("no parachute: a 0.01 m^2 main is written");
  t += fmt::format(
      "[recovery]\ndrogue_cds_m2 = {}\nmain_cds_m2 = {}\nmain_altitude_m = {}\n"
      "inflation_time_s = 0.0  # OpenRocket opens a parachute whole at its event\n\n",
      F(drogue), F(main > 0.0 ? main : 0.01), F(main_alt));
  t += fmt::format("[site]\nelevation_m = {}\n", F(sim->site_altitude_m));
  return t;
}

std::string Importer::Scenario(const OrkSimulation& s) const {
  std::string t;
  t += fmt::format(
      "# Launch conditions of simulation \"{}\" in {} (tvc-tune import-ork).\n"
      "# OpenRocket's results: apogee {} m at {} s, max speed {} m/s, rod exit {} m/s.\n",
      s.name, file_, s.apogee_m ? F(*s.apogee_m) : "-",
      s.time_to_apogee_s ? F(*s.time_to_apogee_s) : "-",
      s.max_speed_mps ? F(*s.max_speed_mps) : "-",
      s.rod_exit_speed_mps ? F(*s.rod_exit_speed_mps) : "-");
  if (s.wind_turbulence > 0.0) {
    t += fmt::format("# not mapped: wind turbulence intensity {} (steady wind here)\n",
                     F(s.wind_turbulence));
  }
  t += fmt::format("name = \"{}\"\n\n", s.name);
  t += fmt::format(
      "[wind]\nspeed_mps = {}\ndirection_deg = {}   # blows from, clockwise from North\n"
      "shear_exponent = 0.0  # OpenRocket's average wind: the same at every height\n"
      "turbulence = false\n\n",
      F(s.wind_speed_mps), F(s.wind_direction_deg));
  t += fmt::format(
      "[thrust]\nmisalignment_deg = 0.0\noffset_m = 0.0\nscale = 0.0\nignition_delay_s = 0.0\n\n"
      "[gimbal]\nzero_offset_deg = 0.0\n\n[imu]\nmounting_error_deg = 0.0\n\n"
      "[rail]\ntilt_deg = {}\ntilt_direction_deg = {}\n\n"
      "[airframe]\nmass = 0.0\ninertia = 0.0\ncd = 0.0\ncg_m = 0.0\n",
      F(s.rod_angle_deg), F(s.rod_direction_deg));
  if (ejection_deploy_ && ejection_delay_s_) {
    t += fmt::format(
        "\n[recovery]\nejection_delay_s = {}  # the motor's ejection charge opens the parachute\n",
        F(*ejection_delay_s_));
  }
  return t;
}

}  // namespace tvc::tuner::ork
