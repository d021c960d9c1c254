// OpenRocket import: the rocket's components, their masses, finishes and stated drag.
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
#include "tvc/core/roll_aero.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner::ork {

void Importer::Body(pugi::xml_node stage) {
  // First pass: the body components in order, with their radii ("auto" takes the neighbour's).
  struct Part {
    pugi::xml_node node;
    std::string kind;
    double len = 0.0;
    MaybeAuto fore, aft;
  };
  std::vector<Part> parts;
  for (pugi::xml_node c : stage.child("subcomponents").children()) {
    const std::string kind = c.name();
    if (kind == "nosecone" || kind == "bodytube" || kind == "transition") {
      Part p{c, kind, Num(c, "length"), {}, {}};
      if (kind == "bodytube") {
        p.fore = p.aft = ParseAuto(c.child_value("radius"));
      } else {
        p.fore =
            kind == "nosecone" ? MaybeAuto{false, 0.0} : ParseAuto(c.child_value("foreradius"));
        p.aft = ParseAuto(c.child_value("aftradius"));
      }
      parts.push_back(p);
    } else if (kind == "podset" || kind == "parallelstage") {
      Fail(Name(c) + ": pods and boosters are not modelled (the SIL flies one axisymmetric body " +
           "of flat fins)");
    } else {
      Unmapped(Name(c) + ": not a body component (nose cone, body tube, transition)");
    }
  }
  if (parts.empty() || parts.front().kind != "nosecone") {
    Fail("the first stage does not start with a nose cone");
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    auto resolve = [&](MaybeAuto& v, bool fore) {
      if (!v.is_auto) return;
      if (fore && i > 0) {
        v.value = parts[i - 1].aft.value;
      } else if (!fore && i + 1 < parts.size() && !parts[i + 1].fore.is_auto) {
        v.value = parts[i + 1].fore.value;
      } else if (i > 0) {
        v.value = parts[i - 1].aft.value;
      }
      v.is_auto = false;
    };
    if (parts[i].kind == "nosecone") {
      resolve(parts[i].aft, false);
    } else if (parts[i].kind == "bodytube") {
      resolve(parts[i].fore, true);
      parts[i].aft = parts[i].fore;
    } else {
      resolve(parts[i].fore, true);
      resolve(parts[i].aft, false);
    }
  }
  double x = 0.0, r = 0.0;
  std::vector<MassProps> masses;
  for (Part& p : parts) {
    const pugi::xml_node c = p.node;
    const double t = Num(c, "thickness");
    const double rho = Density(c);
    // Solid: <filled>true</filled> (body tubes) or a thickness of "filled" (nose cones and
    // transitions in OpenRocket 23 and later).
    const bool filled =
        Flag(c, "filled") || std::string(c.child_value("thickness")).rfind("filled", 0) == 0;
    MassProps own;
    if (p.kind == "nosecone") {
      nose_len_ = p.len;
      nose_r_ = p.aft.value;
      r = nose_r_;
      const std::string shape = c.child_value("shape");
      const double param = Num(c, "shapeparameter", 1.0);
      if (Flag(c, "isflipped")) Unmapped(Name(c) + ": a flipped nose cone (modelled unflipped)");
      // OpenRocket's shape names to ours; its parameter kept for the parameterised families.
      static const std::map<std::string, NoseShape> kShapes = {
          {"ogive", NoseShape::kOgive},
          {"conical", NoseShape::kConical},
          {"ellipsoid", NoseShape::kEllipsoid},
          {"power", NoseShape::kPower},
          {"parabolic", NoseShape::kParabolicSeries},
          {"haack", NoseShape::kHaack}};
      NoseShape ns = NoseShape::kOgive;
      if (const auto it = kShapes.find(shape); it != kShapes.end()) {
        ns = it->second;
      } else {
        Unmapped(Name(c) + ": nose shape \"" + shape + "\", modelled as a tangent ogive");
      }
      if (ns == NoseShape::kOgive && shape == "ogive" && std::abs(param - 1.0) > 1e-9) {
        Unmapped(Name(c) + ": secant ogive (parameter " + F(param) +
                 "), modelled as the tangent ogive");
      }
      if (ns == NoseShape::kPower || ns == NoseShape::kParabolicSeries || ns == NoseShape::kHaack) {
        nose_param_ = param;
        nose_param_given_ = true;
      }
      nose_shape_ = ns;
      // The shell by slices: wall thickness t normal to the surface (solid when filled).
      const double fineness = nose_len_ / (2.0 * nose_r_);
      const int n = 200;
      std::vector<MassProps> slices;
      for (int i = 0; i < n; ++i) {
        const double xa = p.len * i / n, xb = p.len * (i + 1) / n;
        const double ra = nose_r_ * NoseRadiusFraction(ns, nose_param_, fineness, xa / p.len);
        const double rb = nose_r_ * NoseRadiusFraction(ns, nose_param_, fineness, xb / p.len);
        const double ro = 0.5 * (ra + rb);
        const double slope = (rb - ra) / (xb - xa);
        const double ri = filled ? 0.0 : ro - t * std::sqrt(1.0 + slope * slope);
        slices.push_back(Tube(x + xa, xb - xa, ro, std::max(0.0, ri), rho));
      }
      own = Combine(slices);
      // The shoulder, inside the next tube.
      const double sl = Num(c, "aftshoulderlength"), sr = Num(c, "aftshoulderradius");
      const double st = Num(c, "aftshoulderthickness");
      if (sl > 0.0 && sr > 0.0) {
        std::vector<MassProps> v = {own, Tube(x + p.len, sl, sr, sr - st, rho)};
        if (Flag(c, "aftshouldercapped"))
          v.push_back(Tube(x + p.len + sl - st, st, sr - st, 0.0, rho));
        own = Combine(v);
      }
    } else if (p.kind == "bodytube") {
      if (std::abs(p.fore.value - r) > 1e-6) {
        transitions_.push_back({x, 0.0, 2.0 * p.fore.value});
        Note(Name(c) + ": diameter step from " + F(2 * r) + " to " + F(2 * p.fore.value) +
             " m, a zero-length transition");
      }
      r = p.fore.value;
      own = Tube(x, p.len, r, filled ? 0.0 : r - t, rho);
      // A body tube may be the motor mount itself (a minimum-diameter rocket).
      if (c.child("motormount")) MotorMount(c, x, p.len);
    } else {
      if (std::abs(p.fore.value - r) > 1e-6) {
        transitions_.push_back({x, 0.0, 2.0 * p.fore.value});
        Note(Name(c) + ": diameter step at its fore end, a zero-length transition");
      }
      transitions_.push_back({x, p.len, 2.0 * p.aft.value});
      const std::string shape = c.child_value("shape");
      if (shape != "conical") {
        Unmapped(Name(c) + ": transition shape \"" + shape + "\", modelled as conical");
      }
      if (Num(c, "foreshoulderlength") > 0.0 || Num(c, "aftshoulderlength") > 0.0) {
        Unmapped(Name(c) + ": transition shoulders (their mass is left out)");
      }
      const int n = 50;
      std::vector<MassProps> slices;
      for (int i = 0; i < n; ++i) {
        const double xa = p.len * i / n, xb = p.len * (i + 1) / n;
        const double ro = p.fore.value + (p.aft.value - p.fore.value) * (xa + xb) / (2 * p.len);
        const double slope = (p.aft.value - p.fore.value) / p.len;
        slices.push_back(
            Tube(x + xa, xb - xa, ro, filled ? 0.0 : ro - t * std::sqrt(1 + slope * slope), rho));
      }
      own = Combine(slices);
      r = p.aft.value;
    }
    max_r_ = std::max({max_r_, p.fore.value, p.aft.value});
    const double roughness = Roughness(c);
    if (!default_roughness_) default_roughness_ = roughness;
    sections_.push_back({x, x + p.len, roughness, StatedCd(c)});
    const double ro = p.kind == "nosecone" ? nose_r_ : r;
    const bool inherited = cd_inherited_;
    cd_inherited_ = cd_inherited_ || OverridesChildrenCd(c) || c.attribute("tvc-cd-inherited");
    const MassProps kids = Children(c, x, p.len, ro - t, ro);
    cd_inherited_ = inherited;
    masses.push_back(Overrides(c, own, kids));
    x += p.len;
  }
  length_ = x;
  dry_ = Overrides(stage, MassProps{}, Combine(masses));
}

MassProps Importer::Children(pugi::xml_node n, double x, double len, double ri, double ro) {
  std::vector<MassProps> parts;
  for (pugi::xml_node c : n.child("subcomponents").children()) {
    parts.push_back(Component(c, x, len, ri, ro, n.child("subcomponents")));
  }
  return Combine(parts);
}

MassProps Importer::Overrides(pugi::xml_node n, MassProps own, MassProps children) {
  // "overridesubcomponents" is the older files' one flag for all three quantities.
  const bool sub_all = Flag(n, "overridesubcomponents");
  const bool sub_mass = Flag(n, "overridesubcomponentsmass") || sub_all;
  const bool sub_cg = Flag(n, "overridesubcomponentscg") || sub_all;
  const pugi::xml_node om = n.child("overridemass");
  const pugi::xml_node ocg = n.child("overridecg");
  if (om && !sub_mass) own = Scaled(own, std::strtod(om.child_value(), nullptr));
  if (ocg && !sub_cg) own.cg = std::strtod(ocg.child_value(), nullptr);
  MassProps total = Combine({own, children});
  // A subtree's mass override is a point mass at the subtree's centre of mass replacing the
  // components' masses there, while their moments of inertia stay as computed (OpenRocket's
  // MassCalculation: the children's CM weight goes to zero, their inertia bodies remain).
  if (om && sub_mass) total.m = std::strtod(om.child_value(), nullptr);
  if (ocg && sub_cg) total.cg = std::strtod(ocg.child_value(), nullptr);
  return total;
}

MassProps Importer::Component(pugi::xml_node c, double px, double plen, double pri, double pro,
                              pugi::xml_node siblings) {
  const std::string kind = c.name();
  const double len = Num(c, "length");
  const double x = Place(c, px, plen, len);
  const double rho = Density(c);
  const int count = Count(c, "instancecount", 1, 1, kMaxInstances);
  const double sep = Num(c, "instanceseparation");
  std::vector<MassProps> own;
  auto instances = [&](MassProps one) {
    parts_ += count;
    if (parts_ > kMaxParts)
      Fail(Name(c) +
           fmt::format(": more than {} parts in the design, instances counted (the limit)",
                       kMaxParts));
    for (int i = 0; i < count; ++i) {
      MassProps p = one;
      p.cg += i * sep;
      own.push_back(p);
    }
  };
  double child_ri = pri, child_ro = pro;
  if (kind == "innertube") {
    const double ro = Num(c, "outerradius"), t = Num(c, "thickness");
    // A cluster is that many tubes side by side, their offsets from the axis in the moments of
    // inertia (the transverse one averaged over the two axes, as the model is axisymmetric).
    const int tubes = std::max(1, ClusterCount(c.child_value("clusterconfiguration")));
    const double d2 = ClusterOffset2(c);
    MassProps one = Tube(x, len, ro, ro - t, rho);
    one.ia += one.m * d2;
    one.it += one.m * d2 / 2.0;
    for (int k = 0; k < tubes; ++k) instances(one);
    if (c.child("motormount")) MotorMount(c, x, len);
    child_ri = ro - t;
    child_ro = ro;
  } else if (kind == "tubecoupler") {
    const MaybeAuto ro = ParseAuto(c.child_value("outerradius"));
    const double r_out = ro.is_auto ? pri : ro.value, t = Num(c, "thickness");
    instances(Tube(x, len, r_out, r_out - t, rho));
    child_ri = r_out - t;
    child_ro = r_out;
  } else if (kind == "centeringring" || kind == "bulkhead" || kind == "engineblock") {
    const MaybeAuto ro = ParseAuto(c.child_value("outerradius"));
    const double r_out = ro.is_auto ? pri : ro.value;
    double r_in = 0.0;
    if (kind == "centeringring") {
      const MaybeAuto ri = ParseAuto(c.child_value("innerradius"));
      if (ri.is_auto) {
        // The outer radius of an inner tube it overlaps.
        for (pugi::xml_node s : siblings.children("innertube")) {
          const double sl = Num(s, "length");
          const double sx = Place(s, px, plen, sl);
          if (x + len > sx && x < sx + sl) r_in = Num(s, "outerradius");
        }
      } else {
        r_in = ri.value;
      }
    } else if (kind == "engineblock") {
      r_in = r_out - Num(c, "thickness");
    }
    instances(Tube(x, len, r_out, r_in, rho));
  } else if (kind == "launchlug") {
    const double ro = Num(c, "radius"), t = Num(c, "thickness");
    instances(Tube(x, len, ro, ro - t, rho));
    protuberances_.push_back(
        {false, count, x, sep, len, 2 * ro, 2 * (ro - t), 0.0, 0.0, Roughness(c), StatedCd(c)});
  } else if (kind == "railbutton") {
    const double od = Num(c, "outerdiameter"), id = Num(c, "innerdiameter");
    const double h = Num(c, "height"), hb = Num(c, "baseheight"), hf = Num(c, "flangeheight");
    const double inner_h = std::max(0.0, h - hb - hf);
    const double vol = kPi / 4.0 * (od * od * (hb + hf) + id * id * inner_h);
    instances(Packed(x - 0.5 * od, od, 0.5 * od, rho * vol));  // centred on its station
    protuberances_.push_back({true, count, x, sep, 0.0, od, id, h, inner_h, 0.0, StatedCd(c)});
  } else if (kind == "trapezoidfinset" || kind == "ellipticalfinset" || kind == "freeformfinset") {
    Fins(c, px, plen, pro, own);
  } else if (kind == "parachute" || kind == "streamer") {
    const double plen2 = Num(c, "packedlength"), pr = Num(c, "packedradius");
    const double xp = Place(c, px, plen, plen2);
    double m = 0.0;
    if (kind == "parachute") {
      const double d = Num(c, "diameter");
      m = Density(c) * kPi * d * d / 4.0 +
          Num(c, "linecount") * Num(c, "linelength") * Density(c, "linematerial");
      const std::string cd_text = c.child_value("cd");
      const double cd =
          cd_text == "auto" || cd_text.empty() ? 0.8 : std::strtod(cd_text.c_str(), nullptr);
      const double cds = cd * kPi * d * d / 4.0;
      const std::string event = c.child_value("deployevent");
      const double delay = Num(c, "deploydelay");
      if (delay > 0.0) {
        Unmapped(Name(c) + ": deployment delay " + F(delay) + " s (deployed without delay)");
      }
      if (event == "altitude") {
        main_cds_ += cds;
        const double alt = Num(c, "deployaltitude");
        if (main_altitude_ >= 0.0 && std::abs(alt - main_altitude_) > 1e-9) {
          Unmapped(Name(c) + ": a second deployment altitude " + F(alt) + " m (all at " +
                   F(main_altitude_) + " m)");
        }
        main_altitude_ = alt;
      } else if (event == "apogee" || event == "ejection") {
        drogue_cds_ += cds;
        if (event == "ejection") {
          ejection_deploy_ = true;
          Note(Name(c) +
               ": opened by the motor's ejection charge (burnout + delay), as the scenario's "
               "recovery.ejection_delay_s");
        }
      } else {
        Unmapped(Name(c) + ": deployment event \"" + event + "\" (not deployed)");
      }
    } else {
      m = Density(c) * Num(c, "striplength") * Num(c, "stripwidth");
      Unmapped(Name(c) + ": a streamer's drag (its mass is kept)");
    }
    own.push_back(Packed(xp, plen2, pr, m));
  } else if (kind == "shockcord") {
    const double plen2 = Num(c, "packedlength"), pr = Num(c, "packedradius");
    own.push_back(Packed(Place(c, px, plen, plen2), plen2, pr, Num(c, "cordlength") * Density(c)));
  } else if (kind == "masscomponent") {
    const double plen2 = Num(c, "packedlength"), pr = Num(c, "packedradius");
    own.push_back(Packed(Place(c, px, plen, plen2), plen2, pr, Num(c, "mass")));
  } else if (kind == "podset" || kind == "parallelstage" || kind == "tubefinset") {
    Fail(Name(c) + ": " +
         (kind == "tubefinset" ? std::string("tube fins are not modelled")
                               : std::string("pods and boosters are not modelled")) +
         " (the SIL flies one axisymmetric body of flat fins)");
  } else {
    Unmapped(Name(c) + ": component type not modelled");
  }
  const bool aerodynamic = kind == "launchlug" || kind == "railbutton" ||
                           kind == "trapezoidfinset" || kind == "ellipticalfinset" ||
                           kind == "freeformfinset";
  if (!aerodynamic && c.child("overridecd")) {
    Note(Name(c) + ": C_d override " + c.child_value("overridecd") +
         " on a part inside the body (no drag of its own; OpenRocket leaves it out too)");
  }
  const double child_len = kind == "innertube" || kind == "tubecoupler" ? len : plen;
  const double child_x = kind == "innertube" || kind == "tubecoupler" ? x : px;
  const bool inherited = cd_inherited_;
  cd_inherited_ =
      cd_inherited_ || (aerodynamic && OverridesChildrenCd(c)) || c.attribute("tvc-cd-inherited");
  const MassProps kids = Children(c, child_x, child_len, child_ri, child_ro);
  cd_inherited_ = inherited;
  return Overrides(c, Combine(own), kids);
}

void Importer::Fins(pugi::xml_node c, double px, double plen, double body_r,
                    std::vector<MassProps>& parts) {
  const std::string kind = c.name();
  FinSet f;
  f.name = c.child_value("name");
  f.count = c.child("fincount") ? Count(c, "fincount", 3, 1, kMaxFins)
                                : Count(c, "instancecount", 3, 1, kMaxFins);
  f.thickness = Num(c, "thickness");
  f.roughness = Roughness(c);
  f.cd = StatedCd(c);
  const std::string cs = c.child_value("crosssection");
  f.cross_section = cs == "square"    ? FinCrossSection::kSquare
                    : cs == "airfoil" ? FinCrossSection::kAirfoil
                                      : FinCrossSection::kRounded;
  std::vector<std::array<double, 2>> poly;
  double root = 0.0;
  if (kind == "trapezoidfinset") {
    f.shape = FinShape::kTrapezoidal;
    f.root = Num(c, "rootchord");
    f.tip = Num(c, "tipchord");
    f.span = Num(c, "height");
    f.sweep = Num(c, "sweeplength");
    root = f.root;
    poly = {{0, 0}, {f.sweep, f.span}, {f.sweep + f.tip, f.span}, {f.root, 0}};
  } else if (kind == "ellipticalfinset") {
    f.shape = FinShape::kElliptical;
    f.root = Num(c, "rootchord");
    f.span = Num(c, "height");
    root = f.root;
    for (int i = 0; i <= 40; ++i) {
      const double th = kPi * i / 40.0;
      poly.push_back({0.5 * f.root * (1 - std::cos(th)), f.span * std::sin(th)});
    }
  } else {
    f.shape = FinShape::kFreeform;
    for (pugi::xml_node p : c.child("finpoints").children("point")) {
      if (f.points.size() == kMaxFinPoints)
        Fail(Name(c) + fmt::format(": more than {} fin points (the limit)", kMaxFinPoints));
      f.points.push_back({p.attribute("x").as_double(), p.attribute("y").as_double()});
    }
    if (f.points.size() < 3) Fail(Name(c) + ": fewer than 3 fin points");
    const double x0 = f.points.front()[0];
    for (auto& q : f.points) q[0] -= x0;
    root = f.points.back()[0];
    poly = f.points;
  }
  f.root = root;
  const double len = root;
  f.x = Place(c, px, plen, len);
  f.cant = Num(c, "cant");
  if (!(std::abs(f.cant) <= kMaxFinCantDeg))
    Fail(Name(c) +
         fmt::format(": fin cant {} deg beyond +-{} deg", c.child_value("cant"), kMaxFinCantDeg));
  if (Num(c, "filletradius") > 0.0) Unmapped(Name(c) + ": fin fillets (neither mass nor drag)");
  // Mass: planform area (polygon) times thickness, plus the tab; at the planform's centroid.
  double area = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const double cr = a[0] * b[1] - b[0] * a[1];
    area += cr;
    cx += (a[0] + b[0]) * cr;
    cy += (a[1] + b[1]) * cr;
  }
  area *= 0.5;
  if (std::abs(area) < 1e-12) Fail(Name(c) + ": a fin of zero area");
  cx /= 6.0 * area;
  cy /= 6.0 * area;
  area = std::abs(area);
  const double rho = Density(c);
  const double tab = Num(c, "tabheight") * Num(c, "tablength");
  const double m = f.count * rho * f.thickness * (area + tab);
  const double rc = body_r + cy;
  MassProps p;
  p.m = m;
  p.cg = f.x + cx;
  p.ia = m * rc * rc;
  p.it = m * (rc * rc / 2.0 + root * root / 18.0);
  parts.push_back(p);
  // A set of 1 or 2 fins (its mass is kept above) waits for sets of the same fin at the same
  // station to make one set with them (MergeLoneFins).
  if (f.count < 3 || f.count > 8) {
    lone_fins_.push_back({f, Name(c)});
    return;
  }
  fins_.push_back(f);
}

// The component tree within bounds before any of it is read: at most kMaxComponents components,
// nested at most kMaxDepth deep (walked without recursion).
void Importer::CheckTree(pugi::xml_node rocket) {
  std::vector<std::pair<pugi::xml_node, int>> open = {{rocket, 0}};
  int components = 0;
  while (!open.empty()) {
    const auto [n, depth] = open.back();
    open.pop_back();
    for (pugi::xml_node c : n.child("subcomponents").children()) {
      if (++components > kMaxComponents)
        Fail(fmt::format("more than {} components (the limit for a design)", kMaxComponents));
      if (depth + 1 > kMaxDepth)
        Fail(Name(c) +
             fmt::format(": nested more than {} deep (the limit for a design)", kMaxDepth));
      open.push_back({c, depth + 1});
    }
  }
}

// OpenRocket's surface finishes, as roughness heights (its ExternalComponent.Finish).
double Importer::Roughness(pugi::xml_node c) {
  static const std::map<std::string, double> kFinish = {
      {"rough", 500e-6},        {"unfinished", 150e-6}, {"normal", 60e-6}, {"smooth", 20e-6},
      {"finishpolished", 2e-6}, {"polished", 2e-6},     {"mirror", 0.0}};
  const std::string finish = c.child_value("finish");
  if (finish.empty()) return 60e-6;
  if (auto it = kFinish.find(finish); it != kFinish.end()) return it->second;
  Unmapped(Name(c) + ": surface finish \"" + finish + "\" (regular paint, 60 um, is used)");
  return 60e-6;
}

// A part's stated C_d: its own <overridecd>, or 0 inside a part (or stage) whose stated C_d
// covers its subcomponents (their drag is in that one), else none (estimated).
std::optional<double> Importer::StatedCd(pugi::xml_node c) {
  if (cd_inherited_ || c.attribute("tvc-cd-inherited")) return 0.0;
  if (!c.child("overridecd")) return std::nullopt;
  const double cd = Num(c, "overridecd", -1.0);
  if (!(cd >= 0.0 && cd <= kMaxStatedCd)) {
    Fail(Name(c) + ": C_d override " + c.child_value("overridecd") + " must lie in [0, " +
         F(kMaxStatedCd) + "]");
  }
  return cd;
}

// A stage's (or the rocket's) stated C_d adds to the rocket's (aero.cd_added); one that covers
// its subcomponents stands for all their drag, so each part under it states 0.
void Importer::AssemblyCd(pugi::xml_node assembly, const std::vector<pugi::xml_node>& stages) {
  if (!assembly.child("overridecd")) return;
  const double cd = Num(assembly, "overridecd", -1.0);
  if (!(cd >= 0.0 && cd <= kMaxStatedCd)) {
    Fail(Name(assembly) + ": C_d override " + assembly.child_value("overridecd") +
         " must lie in [0, " + F(kMaxStatedCd) + "]");
  }
  cd_added_ += cd;
  if (OverridesChildrenCd(assembly)) {
    for (pugi::xml_node st : stages) {
      for (pugi::xml_node c : st.child("subcomponents").children()) {
        if (!c.attribute("tvc-cd-inherited")) c.append_attribute("tvc-cd-inherited") = "true";
      }
    }
    Note(Name(assembly) + ": C_d " + F(cd) + " stated for it and everything in it");
  } else {
    Note(Name(assembly) + ": C_d " + F(cd) + " stated, added to its parts' own");
  }
}

// Sets of 1 or 2 fins of one planform at one station are one fin set of their total count
// (OpenRocket designs often draw three single-fin sets at 120 deg). One or two fins left alone
// fly with their lift averaged over roll (the model is axisymmetric), noted; more than 8 in one
// set is refused, naming it.
void Importer::MergeLoneFins() {
  std::vector<bool> used(lone_fins_.size(), false);
  for (std::size_t i = 0; i < lone_fins_.size(); ++i) {
    if (used[i]) continue;
    FinSet merged = lone_fins_[i].first;
    std::string names = lone_fins_[i].second;
    for (std::size_t j = i + 1; j < lone_fins_.size(); ++j) {
      const FinSet& a = lone_fins_[i].first;
      const FinSet& b = lone_fins_[j].first;
      const bool same = !used[j] && a.shape == b.shape && a.root == b.root && a.tip == b.tip &&
                        a.span == b.span && a.sweep == b.sweep && a.thickness == b.thickness &&
                        a.points == b.points && std::abs(a.x - b.x) < 1e-6 &&
                        a.roughness == b.roughness && a.cd.has_value() == b.cd.has_value() &&
                        a.cant == b.cant;
      if (!same) continue;
      used[j] = true;
      merged.count += b.count;
      if (merged.cd) *merged.cd += *b.cd;
      names += ", " + lone_fins_[j].second;
    }
    if (merged.count > 8)
      Fail(lone_fins_[i].second + ": " + std::to_string(merged.count) +
           " fins of this planform at this station (a fin set holds at most 8)");
    if (merged.count < 3)
      Note(names + ": " + std::to_string(merged.count) + (merged.count == 1 ? " fin" : " fins") +
           ", flown with their lift averaged over roll (the model is axisymmetric)");
    if (names != lone_fins_[i].second)
      Note(names + ": one set of " + std::to_string(merged.count) + " fins");
    fins_.push_back(merged);
  }
}

}  // namespace tvc::tuner::ork
