// Easing: exact endpoints, monotone, symmetric sigmoid (paper eq. 4).
#include <gtest/gtest.h>

#include "hyojo/model/easing.hpp"
#include "hyojo/error.hpp"

using namespace hyojo;

TEST(Easing, SigmoidEndsExactlyAndIsMonotone) {
  for (double a : {0.5, 4.0, 10.0, 30.0}) {
    EXPECT_EQ(ease(0.0, Easing::Sigmoid, a), 0.0);
    EXPECT_EQ(ease(1.0, Easing::Sigmoid, a), 1.0);
    EXPECT_NEAR(ease(0.5, Easing::Sigmoid, a), 0.5, 1e-12);
    double previous = 0.0;
    for (int i = 1; i <= 100; ++i) {
      const double t = i / 100.0, s = ease(t, Easing::Sigmoid, a);
      EXPECT_GT(s, previous) << "a=" << a << " t=" << t;
      EXPECT_NEAR(s + ease(1.0 - t, Easing::Sigmoid, a), 1.0, 1e-12);  // symmetric
      previous = s;
    }
  }
}

TEST(Easing, SteeperSigmoidIsSlowerAtTheStart) {
  EXPECT_LT(ease(0.1, Easing::Sigmoid, 20.0), ease(0.1, Easing::Sigmoid, 4.0));
  EXPECT_LT(ease(0.1, Easing::Sigmoid, 4.0), ease(0.1, Easing::Linear));
}

TEST(Easing, LinearAndClamping) {
  EXPECT_DOUBLE_EQ(ease(0.3, Easing::Linear), 0.3);
  EXPECT_EQ(ease(-1.0, Easing::Sigmoid), 0.0);
  EXPECT_EQ(ease(2.0, Easing::Sigmoid), 1.0);
  EXPECT_THROW(ease(0.5, Easing::Sigmoid, -1.0), Error);
  EXPECT_THROW(easing_from_name("cubic"), Error);
}
