// [atmosphere] of a scenario file (atmosphere_loader.hpp).
#include "atmosphere_loader.hpp"

#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/tuner/base/fs_util.hpp"
#include "tvc/tuner/formats/era5_reader.hpp"

namespace tvc::tuner {

namespace {

constexpr const char* kProfile = "atmosphere.profile";

// [[a, b, ...], ...]: every element an array of numbers (finite or not: the profile's checks
// name a NaN by its row).
std::vector<std::vector<double>> Rows(const Reader& r) {
  std::vector<std::vector<double>> rows;
  const toml::node* n = r.Find(kProfile);
  const auto* a = n->as_array();
  if (a == nullptr) r.Fail(kProfile, "expected an array of rows [[height_m, ...], ...]");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* row = a->get(i)->as_array();
    const std::string at = "row " + std::to_string(i + 1) + ": ";
    if (row == nullptr) r.Fail(kProfile, at + "expected an array of numbers");
    std::vector<double> values;
    for (std::size_t k = 0; k < row->size(); ++k) {
      const toml::node& e = *row->get(k);
      if (const auto* iv = e.as_integer()) {
        values.push_back(static_cast<double>(iv->get()));
      } else if (const auto* fv = e.as_floating_point()) {
        values.push_back(fv->get());
      } else {
        r.Fail(kProfile, at + "element " + std::to_string(k + 1) + ": expected a number");
      }
    }
    rows.push_back(std::move(values));
  }
  return rows;
}

// The running hash continued over the file's bytes, read in pieces (a weather file may be large).
std::uint64_t HashFile(const std::filesystem::path& path, std::uint64_t hash) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buf(std::size_t{1} << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    hash = Fnv1a64Update(hash, std::string_view(buf.data(), static_cast<std::size_t>(in.gcount())));
  }
  if (!in.eof()) throw std::runtime_error(path.string() + ": cannot read");
  return hash;
}

}  // namespace

void ReadAtmosphere(const Reader& r, const std::filesystem::path& scenario_path,
                    AtmosphereScenario& a, std::uint64_t& hash) {
  const bool has_file = r.Has("atmosphere.file");
  const bool has_profile = r.Has(kProfile);
  const char* place_keys[] = {"atmosphere.time_utc", "atmosphere.latitude_deg",
                              "atmosphere.longitude_deg"};
  if (has_file && has_profile)
    r.Fail(kProfile,
           "give either atmosphere.file (with time_utc, latitude_deg, longitude_deg) "
           "or atmosphere.profile, not both");
  if (has_profile) {
    for (const char* k : place_keys)
      if (r.Has(k)) r.Fail(k, "belongs to atmosphere.file, not to atmosphere.profile");
    a.rows = Rows(r);
    try {
      a.profile =
          std::make_shared<const AtmosphereProfile>(AtmosphereProfile::FromRows(a.rows, kProfile));
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      const std::string prefix = std::string(kProfile) + ": ";
      r.Fail(kProfile, m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m);
    }
    return;
  }
  if (!has_file) {
    for (const char* k : place_keys)
      if (r.Has(k)) r.Fail(k, "needs atmosphere.file (the weather file it refers to)");
    return;
  }
  a.file = *r.OptString("atmosphere.file");
  for (const char* k : place_keys)
    if (!r.Has(k))
      r.Fail(k,
             "missing: atmosphere.file needs time_utc, latitude_deg and "
             "longitude_deg");
  a.time_utc = *r.OptString("atmosphere.time_utc");
  // The file relative to the scenario file.
  const std::filesystem::path weather =
      std::filesystem::path(a.file).is_absolute()
          ? std::filesystem::path(a.file)
          : std::filesystem::absolute(scenario_path).parent_path() / a.file;
  try {
    a.profile = ReadEra5Atmosphere(weather.lexically_normal(), a.time_utc, *a.latitude_deg,
                                   *a.longitude_deg);
  } catch (const Era5Error& e) {
    r.Fail("atmosphere." + e.key, e.what());
  }
  hash = HashFile(weather, hash);
}

}  // namespace tvc::tuner
