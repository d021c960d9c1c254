// OpenRocket import: motor mounts, the motors each configuration flies, and their lookup in a
// motor file (designations as OpenRocket matches them, clusters as one summed motor).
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
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner::ork {

void Importer::MotorMount(pugi::xml_node c, double x, double len) {
  const pugi::xml_node mm = c.child("motormount");
  Mount mount;
  mount.name = Name(c);
  mount.nozzle_x = x + len + Num(mm, "overhang");
  if (std::string(c.name()) == "innertube") {
    mount.count = ClusterCount(c.child_value("clusterconfiguration"));
    if (mount.count == 0)
      Fail(Name(c) + ": cluster \"" + c.child_value("clusterconfiguration") + "\" is not one of " +
           "OpenRocket's arrangements");
    mount.offset2 = ClusterOffset2(c);
  }
  if (Num(c, "radialposition") != 0.0) {
    Fail(Name(c) + ": a motor mount off the rocket's axis (radial position " +
         c.child_value("radialposition") + " m): the SIL flies the thrust on the axis");
  }
  for (pugi::xml_node m : mm.children("motor")) {
    MountMotor motor;
    motor.maker = m.child_value("manufacturer");
    motor.designation = m.child_value("designation");
    motor.delay = m.child_value("delay");
    motor.diameter = Num(m, "diameter");
    motor.length = Num(m, "length");
    mount.motors[m.attribute("configid").value()] = motor;
  }
  const auto ignition = [&](pugi::xml_node n) {
    Ignition i;
    i.event = n.child_value("ignitionevent");
    i.delay_s = Num(n, "ignitiondelay");
    if (!(i.delay_s >= 0.0 && i.delay_s <= 600.0))
      Fail(mount.name + ": ignition delay " + n.child_value("ignitiondelay") +
           " s is not in [0, 600]");
    return i;
  };
  mount.default_ignition = ignition(mm);
  for (pugi::xml_node ic : mm.children("ignitionconfiguration"))
    mount.ignitions[ic.attribute("configid").value()] = ignition(ic);
  mounts_.push_back(std::move(mount));
}

std::vector<Importer::MotorUse> Importer::UsesOf(const std::string& config) {
  std::vector<MotorUse> uses;
  for (const Mount& mount : mounts_) {
    const auto m = mount.motors.find(config);
    if (m == mount.motors.end()) continue;
    const auto i = mount.ignitions.find(config);
    const Ignition& ig = i == mount.ignitions.end() ? mount.default_ignition : i->second;
    if (ig.event == "never") continue;
    // "automatic" is at launch for the only stage (upper stages are refused).
    if (!ig.event.empty() && ig.event != "automatic" && ig.event != "launch")
      Fail(mount.name + ": ignition at \"" + ig.event +
           "\" (motors lit at launch, or a delay after it, are modelled)");
    uses.push_back({&mount, m->second, ig.delay_s});
  }
  return uses;
}

// The motor of a mount in --motors (nullptr, listed as not mapped, when there is none or no file):
// matched as OpenRocket names motors: the maker by its names and the RASP abbreviations;
// the designation exactly, without the delay suffix ("B6" is "B6-0"), up to a trailing
// propellant letter (G64W ~ G64), or a hybrid's common name, the part after its last '-'
// ("2800CC172L-L540" is "L540"); the diameter within 1.5 mm and the length within 10 % (a design
// may hold a motor's older or rounded length: 248 mm for a 240 mm I211W). Among the matches the
// closest in length wins; with none, the one motor of that maker and exact name, noted. A library's
// malformed motors are left out (noted when one is the design's).
const MotorData* Importer::FindMotor(const MountMotor& s) {
  if (!opt_.motors) {
    Unmapped("motor " + s.maker + " " + s.designation +
             ": no motor file given (--motors FILE); give one at run time with --motor");
    return nullptr;
  }
  static const std::map<std::string, std::vector<std::string>> kMakers = {
      {"aerotech", {"at", "aerotech", "aerotech/rcs", "rcs"}},
      {"estes", {"es", "estes"}},
      {"cesaroni", {"cti", "cesaroni", "cesaroni technology"}},
      {"cesaroni technology", {"cti", "cesaroni", "cesaroni technology"}},
      {"quest", {"qu", "quest"}},
      {"apogee", {"ap", "apogee"}},
      {"loki", {"loki", "loki research"}},
      {"loki research", {"loki", "loki research"}},
      {"hypertek", {"ht", "hypertek"}},
      {"animal motor works", {"amw", "animal motor works"}},
      {"kosdon by aerotech", {"kba", "kosdon"}},
      {"sky ripper systems", {"srs", "sky ripper systems"}},
      {"gorilla rocket motors", {"gm", "gorilla"}},
      {"contrail rockets", {"cr", "contrail"}},
  };
  if (opt_.library == nullptr && !library_read_) {
    library_.motors = LoadAllMotors(*opt_.motors, &library_.skipped);
    library_read_ = true;
  }
  const MotorLibrary& library = opt_.library != nullptr ? *opt_.library : library_;
  const std::vector<MotorData>& all = library.motors;
  const std::vector<RaspSkipped>& skipped = library.skipped;
  const std::string maker = Lower(s.maker);
  const auto maker_ok = [&](const std::string& m) {
    const std::string lm = Lower(m);
    if (lm == maker) return true;
    if (auto it = kMakers.find(maker); it != kMakers.end()) {
      return std::find(it->second.begin(), it->second.end(), lm) != it->second.end();
    }
    return false;
  };
  // The design's designation and the names OpenRocket would also find it under.
  std::vector<std::string> names = {Lower(s.designation), Lower(WithoutDelaySuffix(s.designation))};
  if (const auto dash = s.designation.rfind('-');
      dash != std::string::npos && dash + 2 < s.designation.size() &&
      std::isalpha(static_cast<unsigned char>(s.designation[dash + 1])) &&
      std::isdigit(static_cast<unsigned char>(s.designation[dash + 2]))) {
    names.push_back(Lower(s.designation.substr(dash + 1)));
  }
  const auto score_of = [&](const std::string& designation) {
    int best = 0;
    for (const std::string& b : names) {
      const std::string a = Lower(WithoutDelaySuffix(designation));
      const auto letters_after = [](const std::string& longer, size_t from) {
        return std::all_of(longer.begin() + static_cast<std::ptrdiff_t>(from), longer.end(),
                           [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)); });
      };
      if (a == b || Lower(designation) == b) {
        best = std::max(best, 3);
      } else if (b.rfind(a, 0) == 0 && letters_after(b, a.size())) {
        best = std::max(best, 2);
      } else if (a.rfind(b, 0) == 0 && letters_after(a, b.size())) {
        best = std::max(best, 1);
      }
    }
    return best;
  };
  for (const RaspSkipped& k : skipped)
    if (maker_ok(k.maker) && score_of(k.designation) > 0)
      Note("motor " + s.maker + " " + s.designation + ": " + k.message + " (left out of " +
           opt_.motors->string() + ")");
  const MotorData* best = nullptr;
  int best_score = 0;
  double best_length_error = 0.0;
  for (const MotorData& m : all) {
    if (!maker_ok(m.maker)) continue;
    if (std::abs(m.diameter_m - s.diameter) > 1.5e-3) continue;
    const double length_error = std::abs(m.length_m - s.length);
    if (length_error > 0.1 * std::max(m.length_m, s.length)) continue;
    const int score = score_of(m.designation);
    if (score == 0) continue;
    if (score > best_score || (score == best_score && length_error < best_length_error)) {
      best = &m;
      best_score = score;
      best_length_error = length_error;
    }
  }
  // None of those dimensions: the one motor of that maker and name, whatever its size (a
  // hybrid's design often holds its tank and injector in the length), with a note.
  bool noted = false;
  if (best == nullptr) {
    std::vector<const MotorData*> named;
    for (const MotorData& m : all)
      if (maker_ok(m.maker) && score_of(m.designation) == 3) named.push_back(&m);
    if (named.size() == 1) {
      best = named.front();
      best_score = 3;
      best_length_error = std::abs(best->length_m - s.length);
      Note("motor " + s.maker + " " + s.designation + " (" + F(s.diameter * 1e3) + " x " +
           F(s.length * 1e3) + " mm in the design): the only " + best->maker + " " +
           best->designation + " in " + opt_.motors->string() + " is " + F(best->diameter_m * 1e3) +
           " x " + F(best->length_m * 1e3) + " mm; its curve and masses are flown");
      noted = true;
    }
  }
  if (best == nullptr) {
    Unmapped("motor " + s.maker + " " + s.designation + " (" + F(s.diameter * 1e3) + " x " +
             F(s.length * 1e3) + " mm): not in " + opt_.motors->string());
    return nullptr;
  }
  if (!noted && (best_score < 3 || best_length_error > 3e-3)) {
    Note("motor " + s.maker + " " + s.designation + " matched " + best->maker + " " +
         best->designation + " (" + F(best->diameter_m * 1e3) + " x " + F(best->length_m * 1e3) +
         " mm) in " + opt_.motors->string());
  }
  return best;
}

// The motor's name in the airframe file: the library's path (relative to the airframe file when
// that stays near it, else absolute), its maker and designation.
std::string Importer::SpecOf(const MotorData& m) const {
  std::filesystem::path file = std::filesystem::absolute(*opt_.motors);
  const std::filesystem::path out_dir = std::filesystem::absolute(opt_.out).parent_path();
  const std::filesystem::path rel = file.lexically_relative(out_dir);
  int ups = 0;
  for (const auto& part : rel) ups += part == "..";
  if (!rel.empty() && ups <= 2) file = rel;
  return file.generic_string() + ":" + m.maker + ":" + m.designation;
}

// Several motors flown as one (a cluster, or motors lit at different times): the sum of their
// thrust curves, each from its ignition after launch, and of their masses, as a RASP file written
// beside the airframe. The nozzle station is the aft-most nozzle's; the centre of mass is the
// loaded motors', held fixed as for one motor; mass leaves with the summed curve's impulse (exact
// for motors of one exhaust velocity). The motors' offsets from the axis are left out (they add
// to the axial moment of inertia only).
std::string Importer::Composite(const std::vector<MotorUse>& uses, double& nozzle_x, double& length,
                                double& cg_from_nozzle, double& casing_radius,
                                std::vector<const MotorData*>& found) {
  struct Part {
    const MotorData* m;
    int n;
    double t0, nozzle, offset2;
  };
  std::vector<Part> parts;
  std::string name, summary;
  for (const MotorUse& u : uses) {
    const MotorData* m = FindMotor(u.motor);
    if (m == nullptr)
      Fail("motor " + u.motor.maker + " " + u.motor.designation + " of " + u.mount->name +
           " is not in the motor file: every motor of a cluster must be (--motors)");
    parts.push_back({m, u.mount->count, u.ignition_s, u.mount->nozzle_x, u.mount->offset2});
    found.push_back(m);
    const std::string n = u.mount->count > 1 ? std::to_string(u.mount->count) + "x" : "";
    name += (name.empty() ? "" : "+") + n + m->designation;
    summary += (summary.empty() ? "" : ", ") + n + m->maker + " " + m->designation +
               (u.ignition_s > 0.0 ? " lit at " + F(u.ignition_s) + " s" : "");
  }
  std::vector<double> times;
  for (const Part& p : parts)
    for (double t : p.m->time_s) times.push_back(p.t0 + t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  const auto thrust = [](const MotorData& m, double tau) {
    if (tau < 0.0 || tau > m.time_s.back()) return 0.0;
    const auto hi = std::upper_bound(m.time_s.begin(), m.time_s.end(), tau);
    if (hi == m.time_s.end()) return m.thrust_n.back();
    const auto i = static_cast<std::size_t>(hi - m.time_s.begin());
    const double w = (tau - m.time_s[i - 1]) / (m.time_s[i] - m.time_s[i - 1]);
    return m.thrust_n[i - 1] + w * (m.thrust_n[i] - m.thrust_n[i - 1]);
  };
  double propellant = 0.0, loaded = 0.0, moment = 0.0, diameter = 0.0, spin = 0.0;
  double fore = std::numeric_limits<double>::infinity();
  nozzle_x = -std::numeric_limits<double>::infinity();
  for (const Part& p : parts) nozzle_x = std::max(nozzle_x, p.nozzle);
  for (const Part& p : parts) {
    propellant += p.n * p.m->propellant_kg;
    loaded += p.n * p.m->loaded_kg;
    const double cg = p.nozzle - p.m->cg_from_nozzle_m.value_or(0.5 * p.m->length_m);
    moment += p.n * p.m->loaded_kg * cg;
    // The casings as thin tubes about the rocket's axis: radius^2 + offset^2 each.
    spin += p.n * p.m->loaded_kg * (0.25 * p.m->diameter_m * p.m->diameter_m + p.offset2);
    fore = std::min(fore, p.nozzle - p.m->length_m);
    diameter = std::max(diameter, p.m->diameter_m);
  }
  length = nozzle_x - fore;
  cg_from_nozzle = nozzle_x - moment / loaded;
  casing_radius = std::sqrt(spin / loaded);
  std::string eng = fmt::format(
      "; {}: the motors' thrust curves summed, each from its ignition (tvc-tune import-ork, {})\n"
      "{} {} {} 0 {} {} cluster\n",
      summary, file_, name, std::round(diameter * 1e4) / 10, std::round(length * 1e4) / 10,
      F(propellant), F(loaded));
  for (double t : times) {
    if (t <= 0.0) continue;
    double f = 0.0;
    for (const Part& p : parts) f += p.n * thrust(*p.m, t - p.t0);
    eng += fmt::format("{} {}\n", F(t), F(f));
  }
  Note("motors " + summary + ": flown as one motor, their summed curve (" +
       opt_.out.stem().string() + "_motors.eng)");
  return eng;
}

}  // namespace tvc::tuner::ork
