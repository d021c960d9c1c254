// OpenRocket import: cluster arrangements and the mass helpers (tubes, packed items, sums).
#include <cmath>
#include <cstdlib>
#include <map>

#include "ork_importer.hpp"
#include "tvc/core/math.hpp"

namespace tvc::tuner::ork {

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

MassProps Tube(double x0, double len, double ro, double ri, double rho) {
  MassProps p;
  ri = std::clamp(ri, 0.0, ro);
  p.m = rho * kPi * (ro * ro - ri * ri) * len;
  p.cg = x0 + 0.5 * len;
  p.it = p.m * ((ro * ro + ri * ri) / 4.0 + len * len / 12.0);
  p.ia = p.m * (ro * ro + ri * ri) / 2.0;
  return p;
}

MassProps Packed(double x0, double len, double r, double mass) {
  MassProps p;
  p.m = mass;
  p.cg = x0 + 0.5 * len;
  p.it = mass * (r * r / 4.0 + len * len / 12.0);
  p.ia = mass * r * r / 2.0;
  return p;
}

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

}  // namespace tvc::tuner::ork
