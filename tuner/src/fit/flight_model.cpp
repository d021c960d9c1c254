// The point-mass flight flown on past the log; see flight_model.hpp.
#include "flight_model.hpp"

namespace tvc::tuner::fit_detail {

double ModelApogee(const FitData& d, const TranslationalParams<double>& prm, double start_speed) {
  PointMassFlight<double> flight(d, prm, start_speed);
  double apogee = 0.0;
  std::size_t k = 0;
  for (; k + 1 < d.t.size(); ++k) {
    flight.Advance(k);
    apogee = std::max(apogee, flight.p().z());
  }
  // Beyond the log: steps of 0.01 s with the last node's axis until the climb stops.
  double t = d.t.back();
  for (int i = 0; i < 60000 && flight.v().z() > 0.0; ++i) {
    flight.AdvanceFrom(d.t.size() - 1, t, 0.01);
    t += 0.01;
    apogee = std::max(apogee, flight.p().z());
  }
  return apogee;
}

}  // namespace tvc::tuner::fit_detail
