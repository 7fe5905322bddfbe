// Alignment to a recording: espeak-ng at another rate is timed within a frame or two of its own
// phonemes; silence and mismatched lengths are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/speech/alignment.hpp"
#include "hyojo/speech/espeak_voice.hpp"

using namespace hyojo;
using namespace hyojo::speech;

namespace {

// The start of each phoneme that is not a pause.
std::vector<double> sounding_starts(const Synthesis& s) {
  std::vector<double> out;
  for (const auto& p : s.phonemes)
    if (p.name[0] != '_' || p.name == "_j") out.push_back(p.start);
  return out;
}

// `seconds` of silence in front.
Audio delayed(const Audio& a, double seconds) {
  Audio out{std::vector<float>(size_t(seconds * a.sample_rate), 0.0f), a.sample_rate};
  out.samples.insert(out.samples.end(), a.samples.begin(), a.samples.end());
  return out;
}

}  // namespace

TEST(Alignment, TimesASlowerRenderingOfTheSameText) {
  const std::string text = "きょうは、いいてんきですね。さんぽにいきましょう";
  const Synthesis reference = synthesize(text, {"ja", 175, 50});
  const Synthesis slower = synthesize(text, {"ja", 130, 50});
  const auto truth = sounding_starts(slower), times = sounding_starts(reference);
  ASSERT_EQ(truth.size(), times.size());
  const Audio recording = delayed(slower.audio, 0.8);
  const Alignment a = align_to_synthetic(recording.view(), reference.audio.view(), times);
  std::vector<double> errors;
  for (size_t k = 0; k < times.size(); ++k) errors.push_back(std::fabs(a.times[k] - (truth[k] + 0.8)));
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.020);
  EXPECT_LT(errors[size_t(0.95 * (errors.size() - 1))], 0.060);
  EXPECT_NEAR(a.speech_start, 0.8, 0.08);
  EXPECT_GT(a.confidence, 0.3);
}

TEST(Alignment, RefusesSilenceAndLinesOfAnotherLength) {
  const Synthesis reference = synthesize("だいがく");
  const Audio silence{std::vector<float>(16000 * 2, 0.0f), 16000};
  try {
    align_to_synthetic(silence.view(), reference.audio.view(), {0.1});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no speech found in the recording"), std::string::npos) << e.what();
  }
  const Synthesis long_line = synthesize("きょうはいいてんきですね。さんぽにいきましょう。あしたはあめがふるそうです");
  try {
    align_to_synthetic(long_line.audio.view(), reference.audio.view(), {0.1});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be the same line"), std::string::npos) << e.what();
  }
}

TEST(Alignment, SpeechFramesSkipTheQuietEdges) {
  Eigen::VectorXf e = Eigen::VectorXf::Constant(100, -60.0f);
  e.segment(30, 40).setConstant(-10.0f);
  e[10] = -10.0f;  // a click is no speech
  EXPECT_EQ(speech_frames(e), std::make_pair(30, 69));
  EXPECT_EQ(speech_frames(Eigen::VectorXf::Constant(50, -30.0f)), std::make_pair(-1, -1));
}
