// MFCCs: the same sound gives the same coefficients at any sample rate; silence is quiet.
#include <gtest/gtest.h>

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/speech/mfcc.hpp"

using namespace hyojo;
using namespace hyojo::speech;

namespace {

// A vowel-like buzz: a 120 Hz pulse train through two resonances, for `seconds` at `rate`.
Audio buzz(int rate, double seconds) {
  Audio a;
  a.sample_rate = rate;
  const size_t n = size_t(seconds * rate);
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    a.samples.push_back(float(0.3 * std::sin(2 * M_PI * 700 * t) * (0.6 + 0.4 * std::sin(2 * M_PI * 120 * t)) +
                              0.15 * std::sin(2 * M_PI * 1200 * t)));
  }
  return a;
}

}  // namespace

TEST(Mfcc, SameSoundSameCoefficientsAtAnyRate) {
  const Features a = mfcc(buzz(16000, 0.5).view()), b = mfcc(buzz(48000, 0.5).view());
  ASSERT_EQ(a.mfcc.cols(), 13);
  ASSERT_NEAR(double(a.mfcc.rows()), double(b.mfcc.rows()), 1.0);
  const Eigen::RowVectorXf ma = a.mfcc.bottomRows(20).colwise().mean(), mb = b.mfcc.bottomRows(20).colwise().mean();
  // c1..c12 (the envelope's shape) agree; c0 differs only by the window's sample count
  EXPECT_LT((ma.tail(12) - mb.tail(12)).norm(), 0.05 * ma.tail(12).norm() + 0.5) << ma << "\n" << mb;
}

TEST(Mfcc, FramesEveryHopAndSilenceIsQuiet) {
  Audio a = buzz(22050, 1.0);
  for (size_t i = 0; i < a.samples.size() / 2; ++i) a.samples[i] = 0.0f;
  const Features f = mfcc(a.view());
  EXPECT_EQ(f.mfcc.rows(), 1 + int((22050 - 551) / 220.5));
  EXPECT_LT(f.energy_db[10], -90.0f);
  EXPECT_GT(f.energy_db[f.energy_db.size() - 10], -40.0f);
  EXPECT_NEAR(f.time_of(10), 0.1125, 1e-9);
  EXPECT_THROW(mfcc(Audio{{0.0f, 0.0f}, 16000}.view()), Error);
}
