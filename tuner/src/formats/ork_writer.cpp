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

Airframe Importer::Build(AirframeComments& comments) {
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
    if (const MotorData* m = FindMotor(uses[0].motor)) {
      motor_file = SpecOf(*m);
      motor_cg = m->cg_from_nozzle_m.value_or(m->length_m / 2.0);  // the loader's defaults
      casing_radius = m->diameter_m / 2.0;
    }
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

  Airframe a;
  a.name = name_;
  a.body.diameter_m = 2 * nose_r_;
  a.body.length_m = length_;
  a.mass = MassParams{dry_.m, dry_.cg, dry_.it, dry_.ia};
  a.nose.shape = nose_shape_;
  a.nose.length_m = nose_len_;
  a.nose.shape_parameter = nose_param_given_ ? nose_param_ : DefaultShapeParameter(nose_shape_);
  for (const Tr& tr : transitions_) a.transitions.push_back({tr.x, tr.len, tr.aft_d});
  // Each part's finish where it differs from the nose's, which is the airframe's default.
  const double roughness = default_roughness_.value_or(60e-6);
  const auto own = [&](double r) { return r != roughness ? std::optional(r) : std::nullopt; };
  a.fin_sets.clear();
  if (fins_.empty()) {
    FinParams finless;
    finless.count = 0;
    a.fin_sets.push_back(finless);
  }
  for (const FinSet& f : fins_) {
    FinParams p;
    p.count = f.count;
    p.shape = f.shape;
    p.position_m = f.x;
    p.points = f.points;
    p.root_chord_m = f.shape == FinShape::kFreeform ? f.points.back()[0] : f.root;
    p.span_m = f.span;
    if (f.shape == FinShape::kFreeform) {
      p.span_m = 0.0;
      for (const auto& q : f.points) p.span_m = std::max(p.span_m, q[1]);
    }
    p.tip_chord_m = f.tip;
    p.sweep_m = f.sweep;
    p.thickness_m = f.thickness;
    p.cross_section = f.cross_section;
    p.surface_roughness_m = own(f.roughness);
    p.cd = f.cd;
    p.cant_deg = f.cant;
    a.fin_sets.push_back(p);
    comments.fin_sets.push_back("\"" + f.name + "\"");
  }
  for (const Protuberance& q : protuberances_) {
    ProtuberanceParams p;
    p.kind =
        q.button ? ProtuberanceParams::Kind::kRailButton : ProtuberanceParams::Kind::kLaunchLug;
    p.count = q.count;
    p.position_m = q.x;
    if (q.button) {
      p.separation_m = q.sep;
      p.height_m = q.height;
      p.inner_height_m = q.inner_height;
    } else {
      p.length_m = q.len;
      p.surface_roughness_m = own(q.roughness);
    }
    p.outer_diameter_m = q.od;
    p.inner_diameter_m = q.id;
    p.cd = q.cd;
    a.protuberances.push_back(p);
  }
  for (const Section& b : sections_) {
    if (b.roughness == roughness && !b.cd) continue;
    a.body_sections.push_back({b.from, b.to, own(b.roughness), b.cd});
  }
  a.aero.cd_source = DragSource::kGeometry;
  a.aero.surface_roughness_m = roughness;
  a.aero.cd_added = cd_added_;
  // OpenRocket's reference is the widest body section.
  if (max_r_ > nose_r_ + 1e-9) a.aero.reference_area_m2 = kPi * max_r_ * max_r_;
  a.motor.file = motor_file;
  a.motor.position_m = nozzle_x;
  if (motor_cg) a.motor.cg_from_nozzle_m = *motor_cg;
  if (casing_radius) a.motor.casing_radius_m = *casing_radius;
  if (motor_file.empty()) {
    Unmapped(sim->motor_maker + " " + sim->motor_designation +
             " not found: no motor.file (give --motor at run time)");
  }
  // The design has no gimbal: one a quarter of the motor forward of the nozzle, aft of the centre
  // of mass, for passive flights (--control off).
  a.gimbal.pivot_m = std::max(nozzle_x - 0.25 * motor_len, dry_.cg + 0.01);
  a.gimbal.max_angle_deg = 5.0;
  a.rail.length_m = sim->rod_length_m;
  const double main = main_cds_ > 0.0 ? main_cds_ : drogue_cds_;
  if (drogue_cds_ <= 0.0 && main <= 0.0) Unmapped("no parachute: a 0.01 m^2 main is written");
  a.recovery.drogue_cds_m2 = drogue_cds_;
  a.recovery.main_cds_m2 = main > 0.0 ? main : 0.01;
  a.recovery.main_altitude_m = main_cds_ > 0.0 ? main_altitude_ : 0.0;
  a.recovery.inflation_time_s = 0.0;
  a.site.elevation_m = sim->site_altitude_m;

  comments.header.push_back(
      fmt::format("Imported from {} by tvc-tune import-ork ({}).", file_,
                  sim == &none ? "no stored simulation" : "simulation \"" + sim->name + "\""));
  comments.header.push_back(
      "Stations from the nose tip, SI units. Keys are documented in docs/FORMATS.md (Airframe "
      "file).");
  for (const auto& u : result_.unmapped) comments.header.push_back("not mapped: " + u);
  for (const auto& n : result_.notes) comments.header.push_back("note: " + n);
  comments.sections["mass"] = "rocket without motor, from the components' materials and overrides";
  comments.sections["aero"] = "C_d(Mach) from the geometry of each part";
  comments.sections["gimbal"] = "the design has none; for passive flights (--control off)";
  comments.sections["recovery"] = "OpenRocket opens a parachute whole at its event";
  return a;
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
