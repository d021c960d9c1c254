// The launch day's atmosphere from an ERA5 / ECMWF pressure-level reanalysis or forecast file
// (netCDF, read with the netCDF C library): the column of levels over the pad at the launch time,
// as an AtmosphereProfile (tvc/core/atmosphere_profile.hpp) in heights above mean sea level.
//
// What the files hold (the CDS's two netCDF layouts, both read):
//   dimensions time (or valid_time), level (or pressure_level), latitude, longitude, the variables
//   z (geopotential, m^2/s^2), t (temperature, K), u and v (eastward and northward wind, m/s)
//   over (time, level, latitude, longitude), as floats or as packed shorts (value = raw *
//   scale_factor + add_offset; _FillValue / missing_value or NaN: missing);
//   time in "<seconds|minutes|hours|days> since <date>" (ERA5: hours since 1900-01-01, or seconds
//   since 1970-01-01); levels in hPa (millibars) or Pa; latitude ascending or descending; longitude
//   in [-180, 180] or [0, 360).
// The column: at every level, bilinear in latitude and longitude between the four grid points
// around the pad, then linear in time between the two times around the launch (a launch time on a
// file time uses that time alone). The level's pressure is the level's own; its geopotential
// height H = z / g0 becomes the geometric height above sea level h = r0 H / (r0 - H) (r0 the 1976
// standard's, as the ISA's isa::Geopotential inverts). Levels are ordered by height.
//
// Errors (std::runtime_error, the message starting with the file's path; Era5Error::key names the
// [atmosphere] key at fault): a file that does not open or is not netCDF ("file"), a missing
// dimension or variable or one of other dimensions or units ("file"), a time outside the file's
// times or in a gap of them wider than three of its time steps ("time_utc"), a latitude or
// longitude outside its grid ("latitude_deg", "longitude_deg"), a missing value in the cells used
// ("file"). Nothing is returned partially.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tvc/core/atmosphere_profile.hpp"

namespace tvc::tuner {

struct Era5Error : std::runtime_error {
  Era5Error(const std::string& key_in, const std::string& what)
      : std::runtime_error(what), key(key_in) {}
  std::string key;  // "file", "time_utc", "latitude_deg" or "longitude_deg"
};

// ISO 8601 date and time, YYYY-MM-DDTHH:MM[:SS[.fff]] with Z, +HH:MM / -HH:MM or no zone (UTC);
// a space may stand for the T. Seconds since 1970-01-01T00:00:00Z. Throws std::runtime_error
// (naming the text and the form expected) for anything else, or an impossible date.
double ParseUtcTime(const std::string& text);

// The column of `file` at the UTC time (seconds since 1970) and place, ascending in height above
// sea level (see above).
std::vector<AtmosphereLevel> ReadEra5Column(const std::filesystem::path& file, double time_unix_s,
                                            double latitude_deg, double longitude_deg);

// The same as a profile (Datum::kSeaLevel); time_utc as ParseUtcTime reads it (a malformed one
// throws Era5Error with key "time_utc").
std::shared_ptr<const AtmosphereProfile> ReadEra5Atmosphere(const std::filesystem::path& file,
                                                            const std::string& time_utc,
                                                            double latitude_deg,
                                                            double longitude_deg);

}  // namespace tvc::tuner
