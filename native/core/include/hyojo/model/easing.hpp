// Timing curves for frame sequences: linear, or the paper's sigmoid (eq. 4) rescaled to [0, 1].
#pragma once
#include <string>

namespace hyojo {

enum class Easing { Linear, Sigmoid };

inline constexpr double kDefaultSigmoidA = 10.0;

// Progress at t in [0, 1] (clamped). Sigmoid: 1/(1+exp(-a(t-1/2))), shifted and scaled so that
// it is exactly 0 at t = 0 and exactly 1 at t = 1; `a` > 0 sets the steepness.
double ease(double t, Easing easing, double a = kDefaultSigmoidA);

Easing easing_from_name(const std::string& name);  // "linear" | "sigmoid"

}  // namespace hyojo
