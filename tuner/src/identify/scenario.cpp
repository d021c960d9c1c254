// The scenario centred on the identified plant; see identify.hpp.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tvc/tuner/formats/toml_edit.hpp"
#include "tvc/tuner/identify/identify.hpp"

namespace tvc::tuner {

namespace {

// A uniform draw with the mean and sigma of (value, sigma): value -+ sqrt(3) sigma, floored.
std::string Uniform(double value, double sigma, double floor) {
  const double half = std::sqrt(3.0) * sigma;
  const double lo = std::max(floor, value - half);
  const double hi = std::max(lo, value + half);
  return fmt::format("[{:.6g}, {:.6g}]", lo, hi);
}

// The text with the line of `section`'s `key` turned into a comment (the scenario allows a
// spread or its _sigma form, not both: the identified draw replaces the other form).
std::string CommentOutKey(const std::string& text, const std::string& section,
                          const std::string& key) {
  std::string out;
  std::string current;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    const std::size_t first = line.find_first_not_of(" \t");
    const std::string body = first == std::string::npos ? "" : line.substr(first);
    if (!body.empty() && body[0] == '[') {
      const std::size_t close = body.find(']');
      current = close == std::string::npos ? "" : body.substr(1, close - 1);
    } else if (current == section && body.rfind(key, 0) == 0) {
      const std::string rest = body.substr(key.size());
      const std::size_t eq = rest.find_first_not_of(" \t");
      if (eq != std::string::npos && rest[eq] == '=')
        line = "# " + line + "  (replaced by the identified draw)";
    }
    out += line;
    if (end < text.size()) out += '\n';
    pos = end + 1;
  }
  return out;
}

}  // namespace

std::string IdentifiedScenarioToml(const IdentifyResult& r, const Airframe& airframe,
                                   const Scenario& base, const std::string& base_text,
                                   const std::string& log_path) {
  std::vector<std::pair<std::string, std::string>> updates;
  const IdentifiedParameter& tau = r.Get("servo_time_constant_s");
  const double tau0 = airframe.gimbal.time_constant_s;
  if (tau0 > 0.0)
    updates.emplace_back("gimbal.time_constant",
                         Uniform(tau.value / tau0 - 1.0, tau.sigma / tau0, -0.9));
  const IdentifiedParameter& rate = r.Get("servo_rate_dps");
  if (rate.identifiable) {
    const double r0 = airframe.gimbal.rate_limit_dps;
    updates.emplace_back("gimbal.rate_limit",
                         Uniform(rate.value / r0 - 1.0, rate.sigma / r0, -0.9));
  }
  // The identified latency is the mean read age: the scenario's latency plus half its jitter.
  const IdentifiedParameter& lat = r.Get("imu_latency_s");
  updates.emplace_back("imu.latency_s",
                       Uniform(lat.value - 0.5 * base.imu.latency_jitter_s, lat.sigma, 0.0));
  // One spread draws both axes: the uniform that holds both identified offsets with their
  // sigmas.
  const IdentifiedParameter& zx = r.Get("gimbal_zero_x_deg");
  const IdentifiedParameter& zy = r.Get("gimbal_zero_y_deg");
  const double half = std::sqrt(3.0) * std::max(zx.sigma, zy.sigma);
  const bool zero = zx.identifiable && zy.identifiable;  // a bench log's is not
  if (zero) {
    updates.emplace_back("gimbal.zero_offset_deg",
                         fmt::format("[{:.6g}, {:.6g}]", std::min(zx.value, zy.value) - half,
                                     std::max(zx.value, zy.value) + half));
  }
  updates.emplace_back("name",
                       fmt::format("\"{} (hardware identified from {})\"", base.name, log_path));
  std::string text = base_text;
  for (const auto& [dotted, value] : updates) {
    const std::size_t dot = dotted.find('.');
    if (dot == std::string::npos) continue;
    text = CommentOutKey(text, dotted.substr(0, dot), dotted.substr(dot + 1) + "_sigma");
  }
  text = UpdateTomlKeys(text, updates);
  const std::string head = fmt::format(
      "# Written by tvc-tune identify from {}: the [gimbal] time constant{}{} and the [imu]\n"
      "# latency draw the identified values (uniform, the identified mean and sigma);\n"
      "# identified servo time constant {:.4g} +- {:.2g} s, IMU latency (mean read age)\n"
      "# {:.4g} +- {:.2g} s, gimbal zero x {:.3g} +- {:.2g} deg, y {:.3g} +- {:.2g} deg.\n",
      log_path, rate.identifiable ? ", rate limit" : "", zero ? ", the gimbal zero offset" : "",
      tau.value, tau.sigma, lat.value, lat.sigma, zx.value, zx.sigma, zy.value, zy.sigma);
  return head + text;
}

}  // namespace tvc::tuner
