// The sigmoid of paper eq. 4, centred on the middle of the transition.
#include "hyojo/model/easing.hpp"

#include <algorithm>
#include <cmath>

#include "hyojo/error.hpp"

namespace hyojo {

double ease(double t, Easing easing, double a) {
  t = std::clamp(t, 0.0, 1.0);
  if (easing == Easing::Linear) return t;
  if (!(a > 0.0) || !std::isfinite(a))
    throw Error("sigmoid coefficient a must be a positive number, got " + std::to_string(a));
  if (a < 1e-4) return t;  // the rescaled sigmoid tends to linear as a -> 0
  auto sigma = [a](double x) { return 1.0 / (1.0 + std::exp(-a * x)); };
  const double lo = sigma(-0.5), hi = sigma(0.5);
  if (t == 0.0) return 0.0;
  if (t == 1.0) return 1.0;
  return (sigma(t - 0.5) - lo) / (hi - lo);
}

Easing easing_from_name(const std::string& name) {
  if (name == "linear") return Easing::Linear;
  if (name == "sigmoid") return Easing::Sigmoid;
  throw Error("unknown easing '" + name + "' (use linear or sigmoid)");
}

}  // namespace hyojo
