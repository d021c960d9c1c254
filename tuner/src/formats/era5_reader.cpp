// ERA5 / ECMWF pressure-level netCDF -> the launch day's column (era5_reader.hpp).
#include "tvc/tuner/formats/era5_reader.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "tvc/core/atmosphere.hpp"
#include "tvc/tuner/base/fs_util.hpp"

namespace tvc::tuner {

namespace {

// Days from 1970-01-01 to the civil date (proleptic Gregorian; H. Hinnant's days_from_civil).
long long DaysFromCivil(long long y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

bool Leap(long long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// A date and time "YYYY-MM-DD[(T| )HH:MM[:SS[.fff]]]" with an optional zone; `need_zone_ok`
// allows the trailing zone. Returns false on any other text.
bool ParseDateTime(const std::string& s, bool allow_date_only, double& out) {
  std::size_t i = 0;
  auto digits = [&](int n, long long& v) {
    if (i + static_cast<std::size_t>(n) > s.size()) return false;
    v = 0;
    for (int k = 0; k < n; ++k) {
      const char c = s[i + static_cast<std::size_t>(k)];
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
      v = v * 10 + (c - '0');
    }
    i += static_cast<std::size_t>(n);
    return true;
  };
  auto lit = [&](char c) {
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  };
  long long y = 0, mo = 0, d = 0, hh = 0, mm = 0, ss = 0;
  double frac = 0.0;
  if (!digits(4, y) || !lit('-') || !digits(2, mo) || !lit('-') || !digits(2, d)) return false;
  if (mo < 1 || mo > 12) return false;
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int month_days = kDays[mo - 1] + (mo == 2 && Leap(y) ? 1 : 0);
  if (d < 1 || d > month_days) return false;
  if (i == s.size()) {
    if (!allow_date_only) return false;
  } else {
    if (!(lit('T') || lit('t') || lit(' '))) return false;
    if (!digits(2, hh) || !lit(':') || !digits(2, mm)) return false;
    if (lit(':')) {
      if (!digits(2, ss)) return false;
      if (lit('.')) {
        double scale = 0.1;
        const std::size_t start = i;
        while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
          frac += scale * (s[i] - '0');
          scale *= 0.1;
          ++i;
        }
        if (i == start) return false;
      }
    }
    if (hh > 23 || mm > 59 || ss > 59) return false;
  }
  long long zone_s = 0;
  if (lit('Z') || lit('z')) {
  } else if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    const long long sign = s[i] == '-' ? -1 : 1;
    ++i;
    long long zh = 0, zm = 0;
    if (!digits(2, zh)) return false;
    lit(':');
    if (!digits(2, zm) || zh > 23 || zm > 59) return false;
    zone_s = sign * (zh * 3600 + zm * 60);
  }
  if (i != s.size()) return false;
  const long long days = DaysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  out = static_cast<double>(days * 86400 + hh * 3600 + mm * 60 + ss - zone_s) + frac;
  return true;
}

// A netCDF call that must succeed; on failure the file's message.
void Check(int status, const std::string& file, const std::string& what) {
  if (status != NC_NOERR) throw Era5Error("file", file + ": " + what + ": " + nc_strerror(status));
}

std::string TextAttribute(int nc, int var, const char* name) {
  std::size_t len = 0;
  nc_type type = NC_NAT;
  if (nc_inq_att(nc, var, name, &type, &len) != NC_NOERR || type != NC_CHAR) return "";
  std::string s(len, '\0');
  if (nc_get_att_text(nc, var, name, s.data()) != NC_NOERR) return "";
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

bool NumberAttribute(int nc, int var, const char* name, double& out) {
  std::size_t len = 0;
  nc_type type = NC_NAT;
  if (nc_inq_att(nc, var, name, &type, &len) != NC_NOERR || len != 1 || type == NC_CHAR ||
      type == NC_STRING)
    return false;
  return nc_get_att_double(nc, var, name, &out) == NC_NOERR;
}

// The netCDF file, closed on every path out.
class File {
 public:
  explicit File(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw Era5Error("file", path + ": no such weather file");
    Check(nc_open(path.c_str(), NC_NOWRITE, &id_), path, "not a readable netCDF file");
  }
  ~File() { nc_close(id_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  int id() const { return id_; }
  const std::string& path() const { return path_; }

  // The first of `names` that is a variable; -1 when none is.
  int FindVar(std::initializer_list<const char*> names, std::string* found = nullptr) const {
    for (const char* n : names) {
      int v = -1;
      if (nc_inq_varid(id_, n, &v) == NC_NOERR) {
        if (found) *found = n;
        return v;
      }
    }
    return -1;
  }

  // A one-dimensional coordinate variable, as doubles.
  std::vector<double> Coordinate(std::initializer_list<const char*> names, const char* what,
                                 int& dim, int& var) const {
    std::string name;
    var = FindVar(names, &name);
    if (var < 0) {
      std::string list;
      for (const char* n : names) list += (list.empty() ? "" : " or ") + std::string(n);
      throw Era5Error("file", path_ + ": no " + what + " coordinate (" + list + ")");
    }
    int ndims = 0;
    Check(nc_inq_varndims(id_, var, &ndims), path_, name);
    if (ndims != 1) throw Era5Error("file", path_ + ": " + name + " is not one-dimensional");
    Check(nc_inq_vardimid(id_, var, &dim), path_, name);
    std::size_t n = 0;
    Check(nc_inq_dimlen(id_, dim, &n), path_, name);
    if (n == 0) throw Era5Error("file", path_ + ": " + name + " is empty");
    std::vector<double> v(n);
    Check(nc_get_var_double(id_, var, v.data()), path_, "reading " + name);
    for (double x : v)
      if (!std::isfinite(x)) throw Era5Error("file", path_ + ": " + name + " has a missing value");
    return v;
  }

 private:
  std::string path_;
  int id_ = -1;
};

// Seconds since 1970 of each value of a CF time coordinate ("<unit> since <date>").
std::vector<double> UnixTimes(const File& f, int var, const std::vector<double>& values) {
  const std::string units = TextAttribute(f.id(), var, "units");
  const std::size_t since = units.find(" since ");
  double scale = 0.0;
  const std::string unit = since == std::string::npos ? "" : units.substr(0, since);
  if (unit == "seconds" || unit == "second" || unit == "s") scale = 1.0;
  if (unit == "minutes" || unit == "minute") scale = 60.0;
  if (unit == "hours" || unit == "hour" || unit == "h") scale = 3600.0;
  if (unit == "days" || unit == "day") scale = 86400.0;
  std::string epoch = since == std::string::npos ? "" : units.substr(since + 7);
  // "1900-01-01 00:00:00.0", "1970-01-01": a date, a time, no zone (UTC).
  while (!epoch.empty() && epoch.back() == ' ') epoch.pop_back();
  double epoch_s = 0.0;
  if (scale == 0.0 || !ParseDateTime(epoch, true, epoch_s))
    throw Era5Error("file", f.path() + ": time units \"" + units +
                                "\": expected \"<seconds|minutes|hours|days> since <date>\"");
  std::vector<double> t(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) t[i] = epoch_s + scale * values[i];
  return t;
}

std::string FormatUtc(double unix_s) {
  const long long s = static_cast<long long>(std::floor(unix_s));
  long long days = s >= 0 ? s / 86400 : (s - 86399) / 86400;
  const long long sod = s - days * 86400;
  // civil_from_days (H. Hinnant).
  days += 719468;
  const long long era = (days >= 0 ? days : days - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(days - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const long long y = static_cast<long long>(yoe) + era * 400 + (m <= 2 ? 1 : 0);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02lld:%02lld:%02lldZ", y, m, d, sod / 3600,
                (sod / 60) % 60, sod % 60);
  return buf;
}

// The two grid indices around x on the axis (either order) and the weight of the second; a grid
// of one value holds x only when equal. False when x is outside.
bool Bracket(const std::vector<double>& axis, double x, std::size_t& i, double& w) {
  const std::size_t n = axis.size();
  if (n == 1) {
    i = 0;
    w = 0.0;
    return std::abs(x - axis[0]) <= 1e-9;
  }
  const bool ascending = axis.back() > axis.front();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = axis[k], b = axis[k + 1];
    const double lo = ascending ? a : b, hi = ascending ? b : a;
    if (x >= lo && x <= hi) {
      i = k;
      w = (x - a) / (b - a);
      return true;
    }
  }
  return false;
}

std::string Range(const std::vector<double>& axis) {
  const auto [lo, hi] = std::minmax_element(axis.begin(), axis.end());
  return "[" + FormatDouble(*lo) + ", " + FormatDouble(*hi) + "]";
}

// One 4-D variable over (time, level, latitude, longitude) in the hyperslab of the two times,
// all levels, the two latitudes and the two longitudes around the point, unpacked.
struct Slab {
  std::array<std::size_t, 4> start{};
  std::array<std::size_t, 4> count{};
  std::vector<double> v;
  double At(std::size_t t, std::size_t l, std::size_t y, std::size_t x) const {
    return v[((t * count[1] + l) * count[2] + y) * count[3] + x];
  }
};

Slab ReadSlab(const File& f, const char* name, const char* meaning, const std::array<int, 4>& dims,
              const std::array<std::size_t, 4>& start, const std::array<std::size_t, 4>& count) {
  const int var = f.FindVar({name});
  if (var < 0) throw Era5Error("file", f.path() + ": no variable " + name + " (" + meaning + ")");
  int ndims = 0;
  Check(nc_inq_varndims(f.id(), var, &ndims), f.path(), name);
  std::array<int, 4> vd{};
  if (ndims == 4) Check(nc_inq_vardimid(f.id(), var, vd.data()), f.path(), name);
  if (ndims != 4 || vd != dims)
    throw Era5Error("file", f.path() + ": variable " + name +
                                " is not over (time, level, latitude, longitude)");
  Slab s;
  s.start = start;
  s.count = count;
  s.v.resize(count[0] * count[1] * count[2] * count[3]);
  Check(nc_get_vara_double(f.id(), var, start.data(), count.data(), s.v.data()), f.path(),
        std::string("reading ") + name);
  double scale = 1.0, offset = 0.0, fill = 0.0, missing = 0.0;
  NumberAttribute(f.id(), var, "scale_factor", scale);
  NumberAttribute(f.id(), var, "add_offset", offset);
  const bool has_fill = NumberAttribute(f.id(), var, "_FillValue", fill);
  const bool has_missing = NumberAttribute(f.id(), var, "missing_value", missing);
  for (double& x : s.v) {
    if (!std::isfinite(x) || (has_fill && x == fill) || (has_missing && x == missing))
      throw Era5Error("file", f.path() + ": variable " + name +
                                  " has a missing value at the launch's time and place");
    x = x * scale + offset;
  }
  return s;
}

}  // namespace

double ParseUtcTime(const std::string& text) {
  double t = 0.0;
  if (!ParseDateTime(text, false, t))
    throw std::runtime_error("\"" + text +
                             "\": not an ISO 8601 date and time (expected "
                             "YYYY-MM-DDTHH:MM[:SS][Z|+HH:MM], e.g. 2022-08-27T17:00:00Z)");
  return t;
}

std::vector<AtmosphereLevel> ReadEra5Column(const std::filesystem::path& path, double time_unix_s,
                                            double latitude_deg, double longitude_deg) {
  const File f(path.string());
  const std::string& file = f.path();
  int time_dim = -1, level_dim = -1, lat_dim = -1, lon_dim = -1;
  int time_var = -1, level_var = -1, lat_var = -1, lon_var = -1;
  const std::vector<double> time_raw =
      f.Coordinate({"time", "valid_time"}, "time", time_dim, time_var);
  const std::vector<double> level_raw = f.Coordinate({"level", "pressure_level", "isobaricInhPa"},
                                                     "pressure level", level_dim, level_var);
  const std::vector<double> lat = f.Coordinate({"latitude", "lat"}, "latitude", lat_dim, lat_var);
  std::vector<double> lon = f.Coordinate({"longitude", "lon"}, "longitude", lon_dim, lon_var);
  const std::vector<double> times = UnixTimes(f, time_var, time_raw);

  // Levels: hPa (millibars) or Pa.
  const std::string level_units = TextAttribute(f.id(), level_var, "units");
  double to_pa = 0.0;
  if (level_units == "hPa" || level_units == "millibars" || level_units == "mbar" ||
      level_units == "mb")
    to_pa = 100.0;
  if (level_units == "Pa") to_pa = 1.0;
  if (to_pa == 0.0)
    throw Era5Error("file", file + ": pressure level units \"" + level_units +
                                "\": expected hPa, millibars or Pa");

  // Time: the two file times around the launch.
  for (std::size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      throw Era5Error("file", file + ": the times are not in increasing order");
  const std::string when = FormatUtc(time_unix_s);
  if (time_unix_s < times.front() || time_unix_s > times.back())
    throw Era5Error("time_utc", file + ": " + when + " lies outside the file's times (" +
                                    FormatUtc(times.front()) + " to " + FormatUtc(times.back()) +
                                    ")");
  std::size_t it = 0;
  double wt = 0.0;
  std::size_t nt = 1;  // one time, or two to interpolate between
  if (times.size() > 1) {
    it = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time_unix_s) -
                                  times.begin());
    it = std::min(it == 0 ? 0 : it - 1, times.size() - 2);
    const double gap = times[it + 1] - times[it];
    wt = (time_unix_s - times[it]) / gap;
    double step = gap;
    for (std::size_t k = 1; k < times.size(); ++k) step = std::min(step, times[k] - times[k - 1]);
    if (wt >= 1.0) {
      ++it;
      wt = 0.0;
    } else if (wt > 0.0) {
      if (gap > 3.0 * step)
        throw Era5Error("time_utc", file + ": " + when + " falls in a gap of the file's times (" +
                                        FormatUtc(times[it]) + " to " + FormatUtc(times[it + 1]) +
                                        "; its step is " + FormatDouble(step / 3600.0) + " h)");
      nt = 2;
    }
  }

  // Place: bilinear between the four grid points around it.
  std::size_t iy = 0, ix = 0;
  double wy = 0.0, wx = 0.0;
  if (!Bracket(lat, latitude_deg, iy, wy))
    throw Era5Error("latitude_deg", file + ": latitude " + FormatDouble(latitude_deg) +
                                        " deg lies outside the file's grid " + Range(lat));
  double lon_q = longitude_deg;
  const double lon_max = *std::max_element(lon.begin(), lon.end());
  if (lon_q < 0.0 && lon_max > 180.0) lon_q += 360.0;  // a 0..360 grid
  if (lon_q > 180.0 && lon_max <= 180.0) lon_q -= 360.0;
  if (!Bracket(lon, lon_q, ix, wx))
    throw Era5Error("longitude_deg", file + ": longitude " + FormatDouble(longitude_deg) +
                                         " deg lies outside the file's grid " + Range(lon));
  const std::size_t ny = lat.size() > 1 ? 2 : 1, nx = lon.size() > 1 ? 2 : 1;

  const std::array<int, 4> dims{time_dim, level_dim, lat_dim, lon_dim};
  const std::array<std::size_t, 4> start{it, 0, iy, ix};
  const std::array<std::size_t, 4> count{nt, level_raw.size(), ny, nx};
  const Slab z = ReadSlab(f, "z", "geopotential", dims, start, count);
  const Slab t = ReadSlab(f, "t", "temperature", dims, start, count);
  const Slab u = ReadSlab(f, "u", "eastward wind", dims, start, count);
  const Slab v = ReadSlab(f, "v", "northward wind", dims, start, count);

  // Weights of the corners, then of the times.
  auto at = [&](const Slab& s, std::size_t l) {
    double out = 0.0;
    for (std::size_t k = 0; k < nt; ++k) {
      const double w_t = nt == 1 ? 1.0 : (k == 0 ? 1.0 - wt : wt);
      double space = 0.0;
      for (std::size_t y = 0; y < ny; ++y) {
        const double w_y = ny == 1 ? 1.0 : (y == 0 ? 1.0 - wy : wy);
        for (std::size_t x = 0; x < nx; ++x) {
          const double w_x = nx == 1 ? 1.0 : (x == 0 ? 1.0 - wx : wx);
          space += w_y * w_x * s.At(k, l, y, x);
        }
      }
      out += w_t * space;
    }
    return out;
  };
  std::vector<AtmosphereLevel> levels;
  for (std::size_t l = 0; l < level_raw.size(); ++l) {
    const double geopotential_height = at(z, l) / isa::kG0;
    AtmosphereLevel lv;
    lv.height_m =
        isa::kEarthRadius * geopotential_height / (isa::kEarthRadius - geopotential_height);
    lv.temperature_k = at(t, l);
    lv.pressure_pa = level_raw[l] * to_pa;
    lv.wind_east_mps = at(u, l);
    lv.wind_north_mps = at(v, l);
    levels.push_back(lv);
  }
  std::sort(levels.begin(), levels.end(), [](const AtmosphereLevel& a, const AtmosphereLevel& b) {
    return a.height_m < b.height_m;
  });
  return levels;
}

std::shared_ptr<const AtmosphereProfile> ReadEra5Atmosphere(const std::filesystem::path& file,
                                                            const std::string& time_utc,
                                                            double latitude_deg,
                                                            double longitude_deg) {
  double t = 0.0;
  try {
    t = ParseUtcTime(time_utc);
  } catch (const std::runtime_error& e) {
    throw Era5Error("time_utc", e.what());
  }
  std::vector<AtmosphereLevel> levels = ReadEra5Column(file, t, latitude_deg, longitude_deg);
  try {
    return std::make_shared<const AtmosphereProfile>(
        std::move(levels), AtmosphereProfile::Datum::kSeaLevel, file.string());
  } catch (const std::runtime_error& e) {
    throw Era5Error("file", e.what());
  }
}

}  // namespace tvc::tuner
