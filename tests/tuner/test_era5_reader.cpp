// The weather reader (era5_reader.hpp) against the file itself: tests/data/weather's ERA5 file is
// read a second time here with the netCDF C library directly, its packed shorts unpacked and the
// launch's column interpolated by hand (bilinear in latitude and longitude, linear in time); the
// reader's levels, and the scenario's profile at heights above the pad, must agree. Then the
// [atmosphere] keys' errors, each naming the scenario file, the key and the weather file.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "tvc/core/atmosphere_profile.hpp"
#include "tvc/tuner/formats/config_files.hpp"
#include "tvc/tuner/formats/era5_reader.hpp"

namespace tvc::tuner {
namespace {

using testing::ErrorOf;
using testing::ScratchDir;

const std::filesystem::path kWeather = std::filesystem::path(TVC_SOURCE_DIR) / "tests" / "data" /
                                       "weather" / "euroc_2023_all_windows.nc";

// The launch: RocketPy's Cavour example (EuRoC 2023, Constancia), half an hour after a file time
// so that the time interpolation is exercised; the pad at 150 m.
constexpr double kLat = 39.388692, kLon = -8.287814, kSite = 150.0;
const char* kTime = "2023-10-13T13:30:00Z";

void Nc(int status) { ASSERT_EQ(status, NC_NOERR) << nc_strerror(status); }

// The file's column by hand: every value read as the raw short at the four grid points and two
// times around the launch, unpacked with the variable's scale_factor and add_offset.
struct HandColumn {
  std::vector<double> pressure_pa, height_m, temperature_k, east, north;
};

HandColumn ReadByHand() {
  HandColumn c;
  int nc = -1;
  EXPECT_EQ(nc_open(kWeather.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  auto coord = [&](const char* name) {
    int var = -1, dim = -1;
    size_t n = 0;
    EXPECT_EQ(nc_inq_varid(nc, name, &var), NC_NOERR) << name;
    EXPECT_EQ(nc_inq_vardimid(nc, var, &dim), NC_NOERR);
    EXPECT_EQ(nc_inq_dimlen(nc, dim, &n), NC_NOERR);
    std::vector<double> v(n);
    EXPECT_EQ(nc_get_var_double(nc, var, v.data()), NC_NOERR);
    return v;
  };
  const std::vector<double> lon = coord("longitude"), lat = coord("latitude");
  const std::vector<double> level = coord("level"), time = coord("time");
  // The file's layout, as its README states it: latitude descending from 40 by 0.25, longitude
  // ascending from -9 by 0.25, hours since 1900-01-01.
  EXPECT_EQ(lat.front(), 40.0);
  EXPECT_EQ(lat[1], 39.75);
  EXPECT_EQ(lon.front(), -9.0);
  // 2023-10-13T13:00Z in hours since 1900-01-01: 45210 days from 1900-01-01 to 2023-10-13.
  const double t13 = 45210.0 * 24.0 + 13.0;
  const auto it = std::find(time.begin(), time.end(), t13);
  EXPECT_NE(it, time.end());
  const size_t i0 = static_cast<size_t>(it - time.begin());
  EXPECT_EQ(time[i0 + 1], t13 + 1.0);
  const double wt = 0.5;
  // Latitude 39.388692 between 39.5 (index 2) and 39.25 (index 3); longitude -8.287814 between
  // -8.5 (index 2) and -8.25 (index 3).
  const size_t iy = 2, ix = 2;
  const double wy = (kLat - 39.5) / (39.25 - 39.5), wx = (kLon - -8.5) / (-8.25 - -8.5);
  EXPECT_EQ(lat[iy], 39.5);
  EXPECT_EQ(lon[ix], -8.5);
  auto column = [&](const char* name) {
    int var = -1;
    EXPECT_EQ(nc_inq_varid(nc, name, &var), NC_NOERR) << name;
    double scale = 0.0, offset = 0.0;
    EXPECT_EQ(nc_get_att_double(nc, var, "scale_factor", &scale), NC_NOERR);
    EXPECT_EQ(nc_get_att_double(nc, var, "add_offset", &offset), NC_NOERR);
    std::vector<double> out;
    for (size_t l = 0; l < level.size(); ++l) {
      double value = 0.0;
      for (size_t k = 0; k < 2; ++k) {
        for (size_t y = 0; y < 2; ++y) {
          for (size_t x = 0; x < 2; ++x) {
            const size_t index[4] = {i0 + k, l, iy + y, ix + x};
            short raw = 0;
            EXPECT_EQ(nc_get_var1_short(nc, var, index, &raw), NC_NOERR);
            EXPECT_NE(raw, -32767);  // the missing value
            const double w = (k ? wt : 1.0 - wt) * (y ? wy : 1.0 - wy) * (x ? wx : 1.0 - wx);
            value += w * (raw * scale + offset);
          }
        }
      }
      out.push_back(value);
    }
    return out;
  };
  const std::vector<double> z = column("z");
  c.temperature_k = column("t");
  c.east = column("u");
  c.north = column("v");
  for (size_t l = 0; l < level.size(); ++l) {
    c.pressure_pa.push_back(100.0 * level[l]);  // millibars
    const double geo = z[l] / 9.80665;          // geopotential height
    c.height_m.push_back(6356766.0 * geo / (6356766.0 - geo));
  }
  nc_close(nc);
  return c;
}

TEST(Era5Reader, ColumnIsTheFileInterpolatedByHand) {
  const HandColumn hand = ReadByHand();
  const std::vector<AtmosphereLevel> col =
      ReadEra5Column(kWeather, ParseUtcTime(kTime), kLat, kLon);
  ASSERT_EQ(col.size(), hand.pressure_pa.size());
  // The reader orders the levels by height: the file's 1000 hPa level (its last) first.
  for (size_t k = 0; k < col.size(); ++k) {
    const size_t l = col.size() - 1 - k;
    EXPECT_EQ(col[k].pressure_pa, hand.pressure_pa[l]) << k;
    // The same sums of the same products, perhaps in another order: a few ulps.
    EXPECT_NEAR(col[k].height_m, hand.height_m[l], 1e-9 * std::abs(hand.height_m[l]) + 1e-9);
    EXPECT_NEAR(col[k].temperature_k, hand.temperature_k[l], 1e-11 * hand.temperature_k[l]);
    EXPECT_NEAR(col[k].wind_east_mps, hand.east[l], 1e-11 * 50.0);
    EXPECT_NEAR(col[k].wind_north_mps, hand.north[l], 1e-11 * 50.0);
  }
  // Physically the day's column: 1000 hPa near sea level, 850 hPa near 1.5 km, warm at the ground.
  EXPECT_GT(col.front().height_m, -300.0);
  EXPECT_LT(col.front().height_m, 400.0);
  EXPECT_GT(col.front().temperature_k, 280.0);
  EXPECT_LT(col.front().temperature_k, 310.0);
}

TEST(Era5Reader, ScenarioProfileAtThePadFollowsTheFile) {
  // The scenario's profile (sea-level datum) at heights above the pad at 150 m.
  ScratchDir dir;
  const std::filesystem::path weather = dir.path() / "weather";
  std::filesystem::create_directories(weather);
  std::filesystem::copy_file(kWeather, weather / "era5.nc");
  const auto path = dir.Write(
      "day.toml", std::string("[atmosphere]\nfile = \"weather/era5.nc\"\n") + "time_utc = \"" +
                      kTime + "\"\nlatitude_deg = " + std::to_string(kLat) +
                      "\nlongitude_deg = " + std::to_string(kLon) + "\n");
  const Scenario s = LoadScenario(path);
  ASSERT_NE(s.atmosphere.profile, nullptr);
  const AtmosphereProfile& p = *s.atmosphere.profile;
  EXPECT_EQ(p.datum(), AtmosphereProfile::Datum::kSeaLevel);
  const double offset = p.Offset(kSite);
  EXPECT_EQ(offset, kSite);
  const HandColumn hand = ReadByHand();
  // Hand columns ascending in height (the file's order reversed).
  std::vector<double> h(hand.height_m.rbegin(), hand.height_m.rend());
  std::vector<double> t(hand.temperature_k.rbegin(), hand.temperature_k.rend());
  std::vector<double> pa(hand.pressure_pa.rbegin(), hand.pressure_pa.rend());
  std::vector<double> u(hand.east.rbegin(), hand.east.rend());
  std::vector<double> v(hand.north.rbegin(), hand.north.rend());
  // At the levels above the pad up to about 5 km (900, 850, ... hPa): the level's own values.
  int checked = 0;
  for (size_t l = 0; l < h.size() && h[l] < 5000.0; ++l) {
    if (h[l] <= kSite) continue;
    const double z = h[l] - kSite;  // height above the pad
    EXPECT_NEAR(p.Temperature(z + offset), t[l], 1e-9) << pa[l];
    EXPECT_NEAR(p.Pressure(z + offset), pa[l], 1e-9 * pa[l]) << pa[l];
    EXPECT_NEAR(p.Wind(z + offset).x(), u[l], 1e-9) << pa[l];
    EXPECT_NEAR(p.Wind(z + offset).y(), v[l], 1e-9) << pa[l];
    // The figures of docs/VALIDATION.md ("Launch-day weather").
    std::printf(
        "%6.0f hPa  z %7.1f m  T %.4f / %.4f K  p %.1f / %.1f Pa  u %.4f / %.4f  v %.4f / "
        "%.4f m/s (file by hand / reader)\n",
        pa[l] / 100.0, z, t[l], p.Temperature(z + offset), pa[l], p.Pressure(z + offset), u[l],
        p.Wind(z + offset).x(), v[l], p.Wind(z + offset).y());
    ++checked;
  }
  EXPECT_GE(checked, 3);
  // Between levels: the hand interpolation linear in height (T, wind) and in height for ln p.
  // The reader's monotone cubic differs from it by at most (4/27) dx (|m_i - d| + |m_i+1 - d|)
  // (the Hermite basis h10, h11 peak at 4/27), each end slope m lying between the secants d of
  // its neighbouring intervals; that is the tolerance.
  auto secant = [&](const std::vector<double>& y, size_t i) {
    return (y[i + 1] - y[i]) / (h[i + 1] - h[i]);
  };
  auto bound = [&](const std::vector<double>& y, size_t i) {
    const double d = secant(y, i);
    const double left = i > 0 ? std::abs(secant(y, i - 1) - d) : 0.0;
    const double right = i + 2 < h.size() ? std::abs(secant(y, i + 1) - d) : 0.0;
    return 4.0 / 27.0 * (h[i + 1] - h[i]) * (left + right) + 1e-9;
  };
  std::vector<double> lp;
  for (double x : pa) lp.push_back(std::log(x));
  checked = 0;
  for (size_t i = 0; i + 1 < h.size() && h[i + 1] < 5000.0; ++i) {
    if (h[i] <= kSite) continue;
    const double x = 0.5 * (h[i] + h[i + 1]);  // sea-level datum
    const double lin_t = 0.5 * (t[i] + t[i + 1]);
    const double lin_lp = 0.5 * (lp[i] + lp[i + 1]);
    const double lin_u = 0.5 * (u[i] + u[i + 1]);
    EXPECT_NEAR(p.Temperature(x), lin_t, bound(t, i)) << x;
    EXPECT_NEAR(std::log(p.Pressure(x)), lin_lp, bound(lp, i)) << x;
    EXPECT_NEAR(p.Wind(x).x(), lin_u, bound(u, i)) << x;
    std::printf(
        "midway z %7.1f m  T %.4f / %.4f K (bound %.4f)  p %.1f / %.1f Pa  u %.4f / %.4f "
        "m/s (linear by hand / reader)\n",
        x - kSite, lin_t, p.Temperature(x), bound(t, i), std::exp(lin_lp), p.Pressure(x), lin_u,
        p.Wind(x).x());
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

std::string LoadError(const ScratchDir& dir, const std::string& body) {
  const auto path = dir.Write("s.toml", "[atmosphere]\n" + body);
  return ErrorOf([&] { LoadScenario(path); });
}

void ExpectHas(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(Era5Reader, ErrorsNameTheFileAndTheKey) {
  ScratchDir dir;
  std::filesystem::copy_file(kWeather, dir.path() / "era5.nc");
  const std::string file = "file = \"era5.nc\"\n";
  const std::string place = "latitude_deg = 39.39\nlongitude_deg = -8.29\n";
  ExpectHas(LoadError(dir, file + "time_utc = \"2023-10-20T12:00:00Z\"\n" + place),
            {"s.toml:", "atmosphere.time_utc", "era5.nc", "2023-10-20T12:00:00Z",
             "lies outside the file's times (2023-10-12T08:00:00Z to 2023-10-15T18:00:00Z)"});
  // Between two of the file's days: a gap, not an interpolation over the night.
  ExpectHas(LoadError(dir, file + "time_utc = \"2023-10-13T02:00:00Z\"\n" + place),
            {"atmosphere.time_utc", "era5.nc", "falls in a gap of the file's times"});
  ExpectHas(LoadError(dir, file + "time_utc = \"2023-10-13T13:00\"\nlatitude_deg = 41.0\n" +
                               "longitude_deg = -8.29\n"),
            {"s.toml:", "atmosphere.latitude_deg", "era5.nc", "latitude 41 deg lies outside",
             "[39, 40]"});
  ExpectHas(LoadError(dir, file + "time_utc = \"2023-10-13T13:00:00Z\"\nlatitude_deg = 39.4\n" +
                               "longitude_deg = -10.0\n"),
            {"atmosphere.longitude_deg", "era5.nc", "longitude -10 deg lies outside"});
  ExpectHas(LoadError(dir, "file = \"nothere.nc\"\ntime_utc = \"2023-10-13T13:00:00Z\"\n" + place),
            {"s.toml:", "atmosphere.file", "nothere.nc: no such weather file"});
  ExpectHas(LoadError(dir, file + "time_utc = \"13/10/2023 13:00\"\n" + place),
            {"s.toml:", "atmosphere.time_utc", "not an ISO 8601 date and time"});
  ExpectHas(LoadError(dir, file + "time_utc = \"2023-02-30T13:00:00Z\"\n" + place),
            {"atmosphere.time_utc", "not an ISO 8601"});
  ExpectHas(LoadError(dir, file + place), {"atmosphere.time_utc", "missing"});
  // A file that is not netCDF.
  dir.Write("bad.nc", "not a netCDF file\n");
  ExpectHas(LoadError(dir, "file = \"bad.nc\"\ntime_utc = \"2023-10-13T13:00:00Z\"\n" + place),
            {"atmosphere.file", "bad.nc: not a readable netCDF file"});
  // The table form.
  ExpectHas(LoadError(dir, "profile = [[0, 288, 101325, 0, 0], [0, 280, 90000, 0, 0]]\n"),
            {"s.toml:2: atmosphere.profile: row 2: height 0 m: the heights must ascend"});
  ExpectHas(LoadError(dir, "profile = [[0, 288, 101325, 0, 0], [100, nan, 90000, 0, 0]]\n"),
            {"s.toml:2: atmosphere.profile: row 2: not a finite number"});
  ExpectHas(LoadError(dir, "profile = [[0, 288, 101325, 0, 0], [100, 280, 90000, 0]]\n"),
            {"s.toml:2: atmosphere.profile: row 2: expected 5 numbers"});
  ExpectHas(LoadError(dir, "profile = [[0, 288, 101325, 0, 0], [100, 280, 90000, 0, 0]]\n" + file),
            {"atmosphere.profile", "not both"});
}

TEST(Era5Reader, MissingVariableNamesIt) {
  // A file with the coordinates and z, t, u but no v.
  ScratchDir dir;
  const std::filesystem::path f = dir.path() / "no_v.nc";
  int nc = -1;
  Nc(nc_create(f.c_str(), NC_CLOBBER, &nc));
  int d[4], var = -1;
  const char* names[4] = {"time", "level", "latitude", "longitude"};
  const size_t lens[4] = {2, 2, 2, 2};
  for (int k = 0; k < 4; ++k) Nc(nc_def_dim(nc, names[k], lens[k], &d[k]));
  int cv[4];
  for (int k = 0; k < 4; ++k) Nc(nc_def_var(nc, names[k], NC_DOUBLE, 1, &d[k], &cv[k]));
  Nc(nc_put_att_text(nc, cv[0], "units", 31, "hours since 1900-01-01 00:00:00"));
  Nc(nc_put_att_text(nc, cv[1], "units", 3, "hPa"));
  for (const char* v : {"z", "t", "u"}) Nc(nc_def_var(nc, v, NC_FLOAT, 4, d, &var));
  Nc(nc_enddef(nc));
  const double t[2] = {45210.0 * 24.0 + 13.0, 45210.0 * 24.0 + 14.0}, l[2] = {1000.0, 900.0};
  const double la[2] = {40.0, 39.0}, lo[2] = {-9.0, -8.0};
  Nc(nc_put_var_double(nc, cv[0], t));
  Nc(nc_put_var_double(nc, cv[1], l));
  Nc(nc_put_var_double(nc, cv[2], la));
  Nc(nc_put_var_double(nc, cv[3], lo));
  Nc(nc_close(nc));
  ExpectHas(LoadError(dir,
                      "file = \"no_v.nc\"\ntime_utc = \"2023-10-13T13:30:00Z\"\n"
                      "latitude_deg = 39.39\nlongitude_deg = -8.29\n"),
            {"s.toml:", "atmosphere.file", "no_v.nc: no variable v (northward wind)"});
}

TEST(Era5Reader, IsoTimes) {
  EXPECT_EQ(ParseUtcTime("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_EQ(ParseUtcTime("2022-08-27T17:00:00Z"), 1661619600.0);
  EXPECT_EQ(ParseUtcTime("2022-08-27T17:00Z"), 1661619600.0);
  EXPECT_EQ(ParseUtcTime("2022-08-27 17:00:00"), 1661619600.0);  // no zone: UTC
  EXPECT_EQ(ParseUtcTime("2022-08-27T18:00:00+01:00"), 1661619600.0);
  EXPECT_EQ(ParseUtcTime("2022-08-27T16:30:00-00:30"), 1661619600.0);
  EXPECT_DOUBLE_EQ(ParseUtcTime("2024-02-29T00:00:00.25Z"), 1709164800.25);
  for (const char* bad : {"2022-08-27", "2022-8-27T17:00Z", "2022-08-27T25:00Z",
                          "2023-02-29T00:00Z", "2022-08-27T17:00:00Q", "tomorrow", ""})
    EXPECT_THROW(ParseUtcTime(bad), std::runtime_error) << bad;
}

}  // namespace
}  // namespace tvc::tuner
