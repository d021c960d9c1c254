// The OpenRocket importer's parts, shared by its files: the bounds on a design, the mass helpers,
// and the Importer that walks one design (ork_import.cpp reads the archive and runs it,
// ork_components.cpp reads the components, ork_motors.cpp the mounts and the motor lookup,
// ork_writer.cpp builds the airframe and writes the scenario file).
#pragma once

#include <fmt/format.h>

#include <array>
#include <map>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/airframe_writer.hpp"
#include "tvc/tuner/formats/ork_import.hpp"

namespace tvc::tuner::ork {

// Bounds on the counts a design may hold (far above any rocket's, far below what a hostile
// file's number would cost in memory).
inline constexpr int kMaxInstances = 1000;
inline constexpr int kMaxFins = 64;
// The largest C_d override read (OpenRocket takes any; beyond this it is a slip).
inline constexpr double kMaxStatedCd = 100.0;
// The XML inside an .ork: OpenRocket's designs with a dozen stored simulations stay under 30 MB.
inline constexpr std::size_t kMaxOrkXmlBytes = std::size_t{32} << 20;
// Bounds on what a design may hold, so that a hostile file costs bounded memory and time: XML
// elements (checked on the text before it is parsed), components in the rocket's tree and their
// nesting, parts after instancing, a free-form fin's points and the stored simulations.
inline constexpr std::size_t kMaxXmlElements = 1'000'000;
inline constexpr int kMaxComponents = 10'000;
inline constexpr int kMaxDepth = 32;
inline constexpr int kMaxParts = 100'000;
inline constexpr std::size_t kMaxFinPoints = 1'000;
inline constexpr int kMaxSimulations = 1'000;

inline std::string F(double v) { return FormatDouble(v); }

// Mass, centre of mass (station) and moments of inertia about the own centre of mass.
struct MassProps {
  double m = 0.0, cg = 0.0, it = 0.0, ia = 0.0;
};

// "auto 0.025", "auto" or "0.025".
struct MaybeAuto {
  bool is_auto = false;
  double value = 0.0;
};

// OpenRocket's cluster arrangements (ClusterConfiguration): the tubes' centres in units of the
// cluster separation (twice the tube's outer radius times the cluster scale); null for a name
// that is none of them.
const std::vector<std::array<double, 2>>* ClusterPoints(const std::string& name);

int ClusterCount(const std::string& name);

// The mean square distance from the rocket's axis of a cluster's tube centres (an inner tube's
// cluster about its own centre, which is on the axis: the arrangements are centred).
double ClusterOffset2(pugi::xml_node tube);

MassProps Combine(const std::vector<MassProps>& parts);

MassProps Scaled(MassProps p, double mass);

// A thick-walled tube (a disk or rod when ri = 0) of density rho.
MassProps Tube(double x0, double len, double ro, double ri, double rho);

// A packed item (parachute, cord, mass component) as a solid cylinder.
MassProps Packed(double x0, double len, double r, double mass);

MaybeAuto ParseAuto(const std::string& text);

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
  // The airframe the design describes, with the comments its file carries.
  Airframe Build(AirframeComments& comments);
  std::string Scenario(const OrkSimulation& s) const;

  std::string file_;
  ImportOptions opt_;
  ImportResult result_;

  // Body profile.
  std::string name_;
  NoseShape nose_shape_ = NoseShape::kOgive;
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
    std::string name;
    FinShape shape;
    int count;
    double x, root, tip, span, sweep, thickness;
    FinCrossSection cross_section;
    std::vector<std::array<double, 2>> points;
    double roughness = 0.0;
    std::optional<double> cd;
    double cant = 0.0;  // deg, OpenRocket's <cant>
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

}  // namespace tvc::tuner::ork
