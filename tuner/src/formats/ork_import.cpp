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

#include "ork_importer.hpp"
#include "tvc/core/airframe_geometry.hpp"
#include "tvc/core/math.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/motor_file.hpp"

namespace tvc::tuner {
namespace ork {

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
      // Refused when this configuration is the one imported (Build).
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
  AirframeComments comments;
  result_.airframe = Build(comments);
  result_.airframe_toml = AirframeToml(result_.airframe, comments);
  if (!result_.simulations.empty()) {
    result_.scenario_toml = Scenario(result_.simulations[opt_.simulation - 1]);
  }
  return std::move(result_);
}

}  // namespace ork

using ork::kMaxOrkXmlBytes;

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
  return ork::Importer(ork.string(), options).Run(xml);
}

ImportResult ImportOrkBytes(const std::string& bytes, const std::string& name,
                            const ImportOptions& options) {
  std::string xml = OrkXml(bytes, name);
  return ork::Importer(name, options).Run(xml);
}

}  // namespace tvc::tuner
