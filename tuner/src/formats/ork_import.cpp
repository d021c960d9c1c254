// OpenRocket .ork import; see ork_import.hpp for what is mapped.
#include "tvc/tuner/formats/ork_import.hpp"

#include <fmt/format.h>
#include <zip.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <pugixml.hpp>
#include <stdexcept>
#include <vector>

#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {
namespace {

// Bounds on the counts a design may hold (far above any rocket's, far below what a hostile
// file's number would cost in memory).
constexpr int kMaxInstances = 1000;
constexpr int kMaxFins = 64;
// The largest C_d override read (OpenRocket takes any; beyond this it is a slip).
constexpr double kMaxStatedCd = 100.0;
// The XML inside an .ork: OpenRocket's designs with a dozen stored simulations stay under 30 MB.
constexpr std::size_t kMaxOrkXmlBytes = std::size_t{32} << 20;
// Bounds on what a design may hold, so that a hostile file costs bounded memory and time: XML
// elements (checked on the text before it is parsed), components in the rocket's tree and their
// nesting, parts after instancing, a free-form fin's points and the stored simulations.
constexpr std::size_t kMaxXmlElements = 1'000'000;
constexpr int kMaxComponents = 10'000;
constexpr int kMaxDepth = 32;
constexpr int kMaxParts = 100'000;
constexpr std::size_t kMaxFinPoints = 1'000;
constexpr int kMaxSimulations = 1'000;

// OpenRocket's cluster arrangements (ClusterConfiguration): the tubes' centres in units of the
// cluster separation (twice the tube's outer radius times the cluster scale); null for a name
// that is none of them.
const std::vector<std::array<double, 2>>* ClusterPoints(const std::string& name) {
  const double r3 = std::sqrt(3.0), h2 = std::sqrt(0.5), r5 = 1.0 / (2.0 * std::sin(kPi / 5.0));
  const auto ring = [](int n, double r, bool centre) {
    std::vector<std::array<double, 2>> p;
    if (centre) p.push_back({0.0, 0.0});
    for (int k = 0; k < n; ++k) {
      p.push_back({r * std::sin(2.0 * kPi * k / n), r * std::cos(2.0 * kPi * k / n)});
    }
    return p;
  };
  static const std::map<std::string, std::vector<std::array<double, 2>>> kPoints = {
      {"single", {{0.0, 0.0}}},
      {"double", {{-0.5, 0.0}, {0.5, 0.0}}},
      {"3-row", {{-1.0, 0.0}, {0.0, 0.0}, {1.0, 0.0}}},
      {"4-row", {{-1.5, 0.0}, {-0.5, 0.0}, {0.5, 0.0}, {1.5, 0.0}}},
      {"3-ring", {{-0.5, -0.5 / r3}, {0.5, -0.5 / r3}, {0.0, 1.0 / r3}}},
      {"4-ring", {{-0.5, 0.5}, {0.5, 0.5}, {0.5, -0.5}, {-0.5, -0.5}}},
      {"5-ring", ring(5, r5, false)},
      {"6-ring", ring(6, 1.0, false)},
      {"3-star", ring(3, 1.0, true)},
      {"4-star", {{0.0, 0.0}, {-h2, h2}, {h2, h2}, {h2, -h2}, {-h2, -h2}}},
      {"5-star", ring(5, 1.0, true)},
      {"6-star", ring(6, 1.0, true)}};
  const auto it = kPoints.find(name.empty() ? "single" : name);
  return it == kPoints.end() ? nullptr : &it->second;
}

int ClusterCount(const std::string& name) {
  const auto* p = ClusterPoints(name);
  return p == nullptr ? 0 : static_cast<int>(p->size());
}

// The mean square distance from the rocket's axis of a cluster's tube centres (an inner tube's
// cluster about its own centre, which is on the axis: the arrangements are centred).
double ClusterOffset2(pugi::xml_node tube) {
  const auto* points = ClusterPoints(tube.child_value("clusterconfiguration"));
  if (points == nullptr) return 0.0;
  const std::string scale_text = tube.child_value("clusterscale");
  const double scale = scale_text.empty() ? 1.0 : std::strtod(scale_text.c_str(), nullptr);
  const double sep = 2.0 * std::strtod(tube.child_value("outerradius"), nullptr) * scale;
  double sum = 0.0;
  for (const auto& q : *points) sum += q[0] * q[0] + q[1] * q[1];
  const double d2 = sep * sep * sum / static_cast<double>(points->size());
  return std::isfinite(d2) ? d2 : 0.0;
}

std::string F(double v) { return FormatDouble(v); }

// Mass, centre of mass (station) and moments of inertia about the own centre of mass.
struct MassProps {
  double m = 0.0, cg = 0.0, it = 0.0, ia = 0.0;
};

MassProps Combine(const std::vector<MassProps>& parts) {
  MassProps out;
  for (const MassProps& p : parts) {
    out.m += p.m;
    out.cg += p.m * p.cg;
  }
  if (out.m <= 0.0) return MassProps{};
  out.cg /= out.m;
  for (const MassProps& p : parts) {
    out.it += p.it + p.m * (p.cg - out.cg) * (p.cg - out.cg);
    out.ia += p.ia;
  }
  return out;
}

MassProps Scaled(MassProps p, double mass) {
  if (p.m > 0.0) {
    const double k = mass / p.m;
    p.it *= k;
    p.ia *= k;
  }
  p.m = mass;
  return p;
}

// A thick-walled tube (a disk or rod when ri = 0) of density rho.
MassProps Tube(double x0, double len, double ro, double ri, double rho) {
  MassProps p;
  ri = std::clamp(ri, 0.0, ro);
  p.m = rho * kPi * (ro * ro - ri * ri) * len;
  p.cg = x0 + 0.5 * len;
  p.it = p.m * ((ro * ro + ri * ri) / 4.0 + len * len / 12.0);
  p.ia = p.m * (ro * ro + ri * ri) / 2.0;
  return p;
}

// A packed item (parachute, cord, mass component) as a solid cylinder.
MassProps Packed(double x0, double len, double r, double mass) {
  MassProps p;
  p.m = mass;
  p.cg = x0 + 0.5 * len;
  p.it = mass * (r * r / 4.0 + len * len / 12.0);
  p.ia = mass * r * r / 2.0;
  return p;
}

// "auto 0.025", "auto" or "0.025".
struct MaybeAuto {
  bool is_auto = false;
  double value = 0.0;
};

MaybeAuto ParseAuto(const std::string& text) {
  MaybeAuto out;
  std::string t = text;
  if (t.rfind("auto", 0) == 0) {
    out.is_auto = true;
    t = t.substr(4);
  }
  out.value = std::strtod(t.c_str(), nullptr);
  return out;
}

class Importer {
 public:
  Importer(std::string file, const ImportOptions& options)
      : file_(std::move(file)), opt_(options) {}

  ImportResult Run(std::string& xml);  // parsed in place

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(file_ + ": " + what);
  }
  void Unmapped(const std::string& what) { result_.unmapped.push_back(what); }
  void Note(const std::string& what) { result_.notes.push_back(what); }

  static std::string Name(pugi::xml_node n) {
    const std::string name = n.child_value("name");
    return std::string(n.name()) + " \"" + name + "\"";
  }
  static double Num(pugi::xml_node n, const char* child, double fallback = 0.0) {
    const pugi::xml_node c = n.child(child);
    if (!c) return fallback;
    const MaybeAuto v = ParseAuto(c.child_value());
    return v.value;
  }
  // A count read from the design (fins in a set, instances of a part): a whole number in
  // [lo, hi], or the import stops naming the component and the limit. The bound keeps a
  // hostile file's "1e53" from reaching an int or a loop.
  int Count(pugi::xml_node n, const char* child, int fallback, int lo, int hi) const {
    const double v = Num(n, child, fallback);
    if (!(v >= lo && v <= hi) || v != std::floor(v)) {
      Fail(fmt::format("{}: {} {} is not a whole number in [{}, {}]", Name(n), child,
                       n.child_value(child), lo, hi));
    }
    return static_cast<int>(v);
  }
  static bool Flag(pugi::xml_node n, const char* child) {
    return std::string(n.child_value(child)) == "true";
  }
  double Density(pugi::xml_node n, const char* child = "material") const {
    return std::strtod(n.child(child).attribute("density").value(), nullptr);
  }

  // Station of a component's fore end from its axial offset relative to its parent.
  double Place(pugi::xml_node n, double parent_x, double parent_len, double len) {
    pugi::xml_node off = n.child("axialoffset");
    std::string method = off.attribute("method").value();
    if (!off) {
      off = n.child("position");
      method = off.attribute("type").value();
    }
    const double v = std::strtod(off.child_value(), nullptr);
    if (method == "top" || method.empty()) return parent_x + v;
    if (method == "bottom") return parent_x + parent_len - len + v;
    if (method == "middle") return parent_x + 0.5 * (parent_len - len) + v;
    if (method == "absolute") return v;
    Unmapped(Name(n) + ": axial position method \"" + method + "\" (placed at its parent's top)");
    return parent_x + v;
  }

  void Body(pugi::xml_node stage);
  MassProps Component(pugi::xml_node n, double parent_x, double parent_len, double parent_ri,
                      double parent_ro, pugi::xml_node siblings);
  MassProps Children(pugi::xml_node n, double x, double len, double ri, double ro);
  MassProps Overrides(pugi::xml_node n, MassProps own, MassProps children);
  void Fins(pugi::xml_node n, double parent_x, double parent_len, double body_radius,
            std::vector<MassProps>& parts);
  void Simulations(pugi::xml_node root);
  void MotorMount(pugi::xml_node n, double x, double len);
  void MergeLoneFins();
  std::string Toml();
  std::string Scenario(const OrkSimulation& s) const;

  std::string file_;
  ImportOptions opt_;
  ImportResult result_;

  // Body profile.
  std::string name_;
  std::string nose_shape_ = "ogive";
  double nose_param_ = 1.0;
  bool nose_param_given_ = false;
  double nose_len_ = 0.0, nose_r_ = 0.0;
  struct Tr {
    double x, len, aft_d;
  };
  std::vector<Tr> transitions_;
  double length_ = 0.0;
  double max_r_ = 0.0;
  // Drag: each part's finish (roughness height) and stated C_d (OpenRocket's C_d override).
  double Roughness(pugi::xml_node c);
  std::optional<double> StatedCd(pugi::xml_node c);
  static bool OverridesChildrenCd(pugi::xml_node c) {
    return c.child("overridecd") &&
           (Flag(c, "overridesubcomponentscd") || Flag(c, "overridesubcomponents"));
  }
  void AssemblyCd(pugi::xml_node assembly, const std::vector<pugi::xml_node>& stages);
  std::optional<double> default_roughness_;  // the nose's finish, aero.surface_roughness_m
  void CheckTree(pugi::xml_node rocket);
  int parts_ = 0;              // parts instanced so far (kMaxParts)
  bool cd_inherited_ = false;  // inside a part whose stated C_d covers its subcomponents
  double cd_added_ = 0.0;      // stated C_d of the stage and rocket (aero.cd_added)
  struct Section {
    double from, to, roughness;
    std::optional<double> cd;
  };
  std::vector<Section> sections_;
  struct FinSet {
    std::string name, shape;
    int count;
    double x, root, tip, span, sweep, thickness;
    std::string cross_section;
    std::vector<std::array<double, 2>> points;
    double roughness = 0.0;
    std::optional<double> cd;
  };
  std::vector<FinSet> fins_;
  std::vector<std::pair<FinSet, std::string>> lone_fins_;  // sets of 1 or 2 fins, with names
  struct Protuberance {
    bool button;
    int count;
    double x, sep, len, od, id, height, inner_height;
    double roughness = 0.0;
    std::optional<double> cd;  // each one's
  };
  std::vector<Protuberance> protuberances_;
  // Recovery.
  double drogue_cds_ = 0.0, main_cds_ = 0.0, main_altitude_ = -1.0;
  // Motor mounts and the motors of each configuration.
  struct MountMotor {
    std::string maker, designation, delay;
    double diameter = 0.0, length = 0.0;
  };
  struct Ignition {
    std::string event;  // OpenRocket's: automatic, launch, ejection, burnout, never
    double delay_s = 0.0;
  };
  struct Mount {
    std::string name;
    double nozzle_x = 0.0;
    int count = 1;                              // motors in its cluster
    double offset2 = 0.0;                       // their mean square distance from the axis
    std::map<std::string, MountMotor> motors;   // by configuration id
    std::map<std::string, Ignition> ignitions;  // by configuration id
    Ignition default_ignition;
  };
  std::vector<Mount> mounts_;
  // The motors one configuration flies: each mount's, with its ignition after launch.
  struct MotorUse {
    const Mount* mount;
    MountMotor motor;
    double ignition_s;
  };
  std::vector<MotorUse> UsesOf(const std::string& config);
  const MotorData* FindMotor(const MountMotor& m);
  std::string SpecOf(const MotorData& m) const;
  std::string Composite(const std::vector<MotorUse>& uses, double& nozzle_x, double& length,
                        double& cg_from_nozzle, double& casing_radius,
                        std::vector<const MotorData*>& found);
  MotorLibrary library_;
  bool library_read_ = false;
  bool ejection_deploy_ = false;            // a parachute opens at the ejection charge
  std::optional<double> ejection_delay_s_;  // after burnout, for the scenario
  std::string default_config_;
  MassProps dry_;
};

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
      NoseShape ns = NoseShape::kOgive;
      if (shape == "ogive") {
        nose_shape_ = "ogive";
        if (std::abs(param - 1.0) > 1e-9) {
          Unmapped(Name(c) + ": secant ogive (parameter " + F(param) +
                   "), modelled as the tangent ogive");
        }
      } else if (shape == "conical") {
        nose_shape_ = "conical";
        ns = NoseShape::kConical;
      } else if (shape == "ellipsoid") {
        nose_shape_ = "ellipsoid";
        ns = NoseShape::kEllipsoid;
      } else if (shape == "power") {
        nose_shape_ = "power";
        ns = NoseShape::kPower;
        nose_param_ = param;
        nose_param_given_ = true;
      } else if (shape == "parabolic") {
        nose_shape_ = "parabolic_series";
        ns = NoseShape::kParabolicSeries;
        nose_param_ = param;
        nose_param_given_ = true;
      } else if (shape == "haack") {
        nose_shape_ = "haack";
        ns = NoseShape::kHaack;
        nose_param_ = param;
        nose_param_given_ = true;
      } else {
        Unmapped(Name(c) + ": nose shape \"" + shape + "\", modelled as a tangent ogive");
      }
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
  f.cross_section = cs == "square" ? "square" : cs == "airfoil" ? "airfoil" : "rounded";
  std::vector<std::array<double, 2>> poly;
  double root = 0.0;
  if (kind == "trapezoidfinset") {
    f.shape = "trapezoidal";
    f.root = Num(c, "rootchord");
    f.tip = Num(c, "tipchord");
    f.span = Num(c, "height");
    f.sweep = Num(c, "sweeplength");
    root = f.root;
    poly = {{0, 0}, {f.sweep, f.span}, {f.sweep + f.tip, f.span}, {f.root, 0}};
  } else if (kind == "ellipticalfinset") {
    f.shape = "elliptical";
    f.root = Num(c, "rootchord");
    f.span = Num(c, "height");
    root = f.root;
    for (int i = 0; i <= 40; ++i) {
      const double th = kPi * i / 40.0;
      poly.push_back({0.5 * f.root * (1 - std::cos(th)), f.span * std::sin(th)});
    }
  } else {
    f.shape = "freeform";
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
  if (Num(c, "cant") != 0.0)
    Unmapped(Name(c) + ": fin cant " + c.child_value("cant") + " (not modelled)");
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
                        a.roughness == b.roughness && a.cd.has_value() == b.cd.has_value();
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

void Importer::Simulations(pugi::xml_node root) {
  int stored = 0;
  for (pugi::xml_node s : root.child("simulations").children("simulation")) {
    if (++stored > kMaxSimulations)
      Fail(
          fmt::format("more than {} stored simulations (the limit for a design)", kMaxSimulations));
    OrkSimulation sim;
    sim.name = s.child_value("name");
    const pugi::xml_node c = s.child("conditions");
    sim.config_id = c.child_value("configid");
    std::vector<MotorUse> uses;
    try {
      uses = UsesOf(sim.config_id);
    } catch (const std::runtime_error&) {
      // Refused when this configuration is the one imported (Toml).
    }
    for (const MotorUse& u : uses) {
      if (sim.motor_designation.empty()) {
        sim.motor_maker = u.motor.maker;
        sim.motor_designation = u.motor.designation;
        sim.motor_diameter_m = u.motor.diameter;
        sim.motor_length_m = u.motor.length;
      }
      if (!sim.motors.empty()) sim.motors += " + ";
      if (u.mount->count > 1) sim.motors += std::to_string(u.mount->count) + " x ";
      sim.motors += u.motor.maker + " " + u.motor.designation;
      if (u.ignition_s > 0.0) sim.motors += " (lit at " + F(u.ignition_s) + " s)";
    }
    sim.rod_length_m = Num(c, "launchrodlength");
    sim.rod_angle_deg = Num(c, "launchrodangle");
    sim.rod_direction_deg = Num(c, "launchroddirection");
    sim.wind_speed_mps = Num(c, "windaverage");
    sim.wind_direction_deg = Num(c, "winddirection") * 180.0 / kPi;
    sim.wind_turbulence = Num(c, "windturbulence");
    sim.site_altitude_m = Num(c, "launchaltitude");
    for (pugi::xml_node x : s.children("extension")) {
      std::string id = x.attribute("extensionid").value();
      if (const auto dot = id.rfind('.'); dot != std::string::npos) id = id.substr(dot + 1);
      sim.extensions.push_back(id);
    }
    if (const pugi::xml_node fd = s.child("flightdata")) {
      auto attr = [&](const char* a) -> std::optional<double> {
        const pugi::xml_attribute v = fd.attribute(a);
        if (!v) return std::nullopt;
        return v.as_double();
      };
      sim.apogee_m = attr("maxaltitude");
      sim.time_to_apogee_s = attr("timetoapogee");
      sim.max_speed_mps = attr("maxvelocity");
      sim.rod_exit_speed_mps = attr("launchrodvelocity");
    }
    result_.simulations.push_back(sim);
  }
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
  t += fmt::format("[nose]\nshape = \"{}\"\nlength_m = {}\n", nose_shape_, F(nose_len_));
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
                     f.name, f.count, f.shape, F(f.x));
    if (f.shape == "freeform") {
      t += "points = [";
      for (std::size_t i = 0; i < f.points.size(); ++i) {
        t += fmt::format("{}[{}, {}]", i ? ", " : "", F(f.points[i][0]), F(f.points[i][1]));
      }
      t += "]\n";
    } else {
      t += fmt::format("root_chord_m = {}\nspan_m = {}\n", F(f.root), F(f.span));
      if (f.shape == "trapezoidal") {
        t += fmt::format("tip_chord_m = {}\nsweep_m = {}\n", F(f.tip), F(f.sweep));
      }
    }
    t += fmt::format("thickness_m = {}\ncross_section = \"{}\"\n", F(f.thickness), f.cross_section);
    if (f.roughness != roughness) t += fmt::format("surface_roughness_m = {}\n", F(f.roughness));
    if (f.cd) t += fmt::format("cd = {}   # stated in the design\n", F(*f.cd));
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

ImportResult Importer::Run(std::string& xml) {
  if (const auto tags = static_cast<std::size_t>(std::count(xml.begin(), xml.end(), '<'));
      tags > 2 * kMaxXmlElements) {
    Fail(fmt::format("rocket.ork holds more than {} XML elements (the limit for a design)",
                     kMaxXmlElements));
  }
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer_inplace(xml.data(), xml.size());
  if (!ok) Fail(std::string("rocket.ork is not well-formed XML: ") + ok.description());
  const pugi::xml_node root = doc.child("openrocket");
  if (!root) Fail("no <openrocket> document (not an OpenRocket design)");
  const pugi::xml_node rocket = root.child("rocket");
  if (!rocket) Fail("no <rocket> in the design");
  CheckTree(rocket);
  name_ = rocket.child_value("name");
  for (pugi::xml_node mc : rocket.children("motorconfiguration")) {
    if (std::string(mc.attribute("default").value()) == "true") {
      default_config_ = mc.attribute("configid").value();
    }
  }
  const std::string ref = rocket.child_value("referencetype");
  if (!ref.empty() && ref != "maximum") {
    Unmapped("reference type \"" + ref + "\" (the widest body section is used)");
  }
  std::vector<pugi::xml_node> stages;
  for (pugi::xml_node s : rocket.child("subcomponents").children("stage")) stages.push_back(s);
  if (stages.empty()) Fail("no stage in the rocket");
  AssemblyCd(rocket, stages);
  for (pugi::xml_node st : stages) AssemblyCd(st, {st});
  // Stages that fly the powered ascent together are one rocket: the motors in the last (lowest)
  // stage alone, every stage below the top separating at the ejection charge or never (a payload
  // section on a booster). True staging, a motor in an upper stage or a separation before the
  // ejection, is refused: the SIL flies one body.
  pugi::xml_document stack;
  if (stages.size() > 1) {
    const auto has_motor = [](pugi::xml_node st) {
      return !st.select_nodes(".//motormount/motor").empty();
    };
    for (std::size_t i = 0; i + 1 < stages.size(); ++i)
      if (has_motor(stages[i]))
        Fail(Name(stages[i]) + ": a motor in an upper stage (staging is not modelled; import " +
             "a single-stage design)");
    for (std::size_t i = 1; i < stages.size(); ++i) {
      std::string event = stages[i].child("separationconfiguration").child_value("separationevent");
      if (event.empty()) event = stages[i].child_value("separationevent");
      if (!event.empty() && event != "ejection" && event != "never")
        Fail(Name(stages[i]) + ": separates at \"" + event +
             "\" (staging during the ascent is not modelled)");
    }
    pugi::xml_node all = stack.append_child("stage").append_child("subcomponents");
    for (pugi::xml_node st : stages)
      for (pugi::xml_node c : st.child("subcomponents").children()) all.append_copy(c);
    for (std::size_t i = 1; i < stages.size(); ++i)
      Unmapped(Name(stages[i]) + ": flown with the stages above it (their separation at the " +
               "ejection charge is not modelled)");
    Body(stack.child("stage"));
  } else {
    Body(stages.front());
  }
  MergeLoneFins();
  Simulations(root);
  result_.mass_kg = dry_.m;
  result_.cg_m = dry_.cg;
  result_.inertia_transverse_kgm2 = dry_.it;
  result_.inertia_axial_kgm2 = dry_.ia;
  result_.airframe_toml = Toml();
  if (!result_.simulations.empty()) {
    result_.scenario_toml = Scenario(result_.simulations[opt_.simulation - 1]);
  }
  return std::move(result_);
}

}  // namespace

namespace {

std::string OrkXml(const std::string& bytes, const std::string& file) {
  const std::filesystem::path ork(file);
  if (bytes.rfind("<?xml", 0) == 0 || bytes.rfind("<openrocket", 0) == 0) {
    if (bytes.size() > kMaxOrkXmlBytes) {
      throw std::runtime_error(fmt::format("{}: larger than {} MiB (the limit for a design)", file,
                                           kMaxOrkXmlBytes >> 20));
    }
    return bytes;
  }
  if (bytes.size() < 4 || bytes.compare(0, 2, "PK") != 0) {
    throw std::runtime_error(ork.string() +
                             ": neither a zip archive nor XML (not an OpenRocket .ork file)");
  }
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
  if (src == nullptr) throw std::runtime_error(ork.string() + ": " + zip_error_strerror(&err));
  zip_t* za = zip_open_from_source(src, ZIP_RDONLY, &err);
  if (za == nullptr) {
    zip_source_free(src);
    const std::string what = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw std::runtime_error(ork.string() + ": not a readable zip archive (" + what + ")");
  }
  std::unique_ptr<zip_t, int (*)(zip_t*)> archive(za, zip_close);
  zip_int64_t index = zip_name_locate(za, "rocket.ork", 0);
  if (index < 0) {
    // Older files name the document after the design: take the first .ork entry.
    for (zip_int64_t i = 0; i < zip_get_num_entries(za, 0); ++i) {
      const std::string name = zip_get_name(za, static_cast<zip_uint64_t>(i), 0);
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".ork") == 0) {
        index = i;
        break;
      }
    }
  }
  if (index < 0) throw std::runtime_error(ork.string() + ": the archive holds no rocket.ork");
  zip_stat_t st;
  zip_stat_init(&st);
  zip_stat_index(za, static_cast<zip_uint64_t>(index), 0, &st);
  const auto too_large = [&] {
    return std::runtime_error(fmt::format(
        "{}: rocket.ork inflates to more than {} MiB (the limit for a design; a zip bomb?)",
        ork.string(), kMaxOrkXmlBytes >> 20));
  };
  if ((st.valid & ZIP_STAT_SIZE) != 0 && st.size > kMaxOrkXmlBytes) throw too_large();
  std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> f(
      zip_fopen_index(za, static_cast<zip_uint64_t>(index), 0), zip_fclose);
  if (!f) throw std::runtime_error(ork.string() + ": cannot open rocket.ork in the archive");
  // Read in pieces up to the limit, whatever size the archive declares.
  std::string xml;
  std::vector<char> chunk(std::size_t{1} << 20);
  while (true) {
    const zip_int64_t got = zip_fread(f.get(), chunk.data(), chunk.size());
    if (got < 0) throw std::runtime_error(ork.string() + ": rocket.ork is damaged in the archive");
    if (got == 0) break;
    if (xml.size() + static_cast<std::size_t>(got) > kMaxOrkXmlBytes) throw too_large();
    xml.append(chunk.data(), static_cast<std::size_t>(got));
  }
  if ((st.valid & ZIP_STAT_SIZE) != 0 && xml.size() != st.size) {
    throw std::runtime_error(ork.string() + ": rocket.ork is truncated in the archive");
  }
  return xml;
}

}  // namespace

std::string ReadOrkXml(const std::filesystem::path& ork) {
  return OrkXml(ReadFile(ork), ork.string());
}

ImportResult ImportOrk(const std::filesystem::path& ork, const ImportOptions& options) {
  std::string xml = ReadOrkXml(ork);
  return Importer(ork.string(), options).Run(xml);
}

ImportResult ImportOrkBytes(const std::string& bytes, const std::string& name,
                            const ImportOptions& options) {
  std::string xml = OrkXml(bytes, name);
  return Importer(name, options).Run(xml);
}

}  // namespace tvc::tuner
