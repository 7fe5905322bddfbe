// espeak-ng's Japanese voice, for real: audio comes out, phonemes are timed, and every kana row
// maps onto Hyojo's morae.
#include <gtest/gtest.h>

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/speech/espeak_voice.hpp"
#include "hyojo/speech/mora_mapping.hpp"

using namespace hyojo;
using namespace hyojo::speech;

TEST(EspeakVoice, SpeaksWithTimedPhonemes) {
  const Synthesis s = synthesize("だいがく");
  EXPECT_EQ(s.audio.sample_rate, 22050);
  EXPECT_GT(s.audio.duration(), 0.3);
  EXPECT_LT(s.audio.duration(), 1.5);
  std::string names;
  for (const auto& p : s.phonemes) names += p.name + " ";
  EXPECT_EQ(names.substr(0, 14), "d a i g a k u ") << names;
  for (size_t i = 1; i < s.phonemes.size(); ++i) EXPECT_GE(s.phonemes[i].start, s.phonemes[i - 1].start);
  double peak = 0;
  for (float x : s.audio.samples) peak = std::max(peak, double(std::fabs(x)));
  EXPECT_GT(peak, 0.05);
}

TEST(EspeakVoice, RateAndPitchChangeTheVoice) {
  const Synthesis slow = synthesize("こんにちは", {"ja", 120, 50});
  const Synthesis fast = synthesize("こんにちは", {"ja", 220, 50});
  EXPECT_GT(slow.audio.duration(), 1.4 * fast.audio.duration());
  EXPECT_NO_THROW(synthesize("こんにちは", {"ja+f2", 175, 80}));
  EXPECT_THROW(synthesize("こんにちは", {"no-such-voice", 175, 50}), Error);
  EXPECT_THROW(synthesize("こんにちは", {"ja", 175, 101}), Error);
}

TEST(EspeakVoice, EveryKanaRowMapsOntoMorae) {
  // (kana, onset) per mora: each row of the chart, youon, ン ッ ー in context.
  const std::vector<std::vector<MoraSpec>> words = {
      {{"カ", "cv", "k", "a"}, {"キ", "cv", "k", "i"}, {"ク", "cv", "k", "u"}, {"ケ", "cv", "k", "e"}},
      {{"サ", "cv", "s", "a"}, {"シ", "cv", "sh", "i"}, {"ス", "cv", "s", "u"}, {"ソ", "cv", "s", "o"}},
      {{"ザ", "cv", "z", "a"}, {"ジ", "cv", "j", "i"}, {"ズ", "cv", "z", "u"}, {"ゾ", "cv", "z", "o"}},
      {{"タ", "cv", "t", "a"}, {"チ", "cv", "ch", "i"}, {"ツ", "cv", "ts", "u"}, {"ト", "cv", "t", "o"}},
      {{"ナ", "cv", "n", "a"}, {"ハ", "cv", "h", "a"}, {"ヒ", "cv", "h", "i"}, {"フ", "cv", "f", "u"}},
      {{"バ", "cv", "b", "a"}, {"パ", "cv", "p", "a"}, {"マ", "cv", "m", "a"}, {"ヤ", "cv", "y", "a"}},
      {{"ラ", "cv", "r", "a"}, {"ワ", "cv", "w", "a"}, {"ヲ", "vowel", "", "o"}, {"ン", "hatsuon", "", ""}},
      {{"キャ", "cv", "ky", "a"}, {"シュ", "cv", "sh", "u"}, {"チョ", "cv", "ch", "o"}, {"ニャ", "cv", "ny", "a"}},
      {{"リョ", "cv", "ry", "o"}, {"ギャ", "cv", "gy", "a"}, {"ピュ", "cv", "py", "u"}, {"ミョ", "cv", "my", "o"}},
      {{"ガ", "cv", "g", "a"}, {"ッ", "sokuon", "", ""}, {"コ", "cv", "k", "o"}, {"ウ", "vowel", "", "u"}},
      {{"コ", "cv", "k", "o"}, {"ー", "long", "", "o"}, {"ヒ", "cv", "h", "i"}, {"ー", "long", "", "i"}},
      {{"サ", "cv", "s", "a"}, {"ン", "hatsuon", "", ""}, {"ポ", "cv", "p", "o"}, {"、", "pause", "", ""},
       {"テ", "cv", "t", "e"}, {"ン", "hatsuon", "", ""}},
      {{"フ", "cv", "f", "u"}, {"ファ", "cv", "f", "a"}, {"ティ", "cv", "t", "i"}, {"ヴァ", "cv", "v", "a"}},
  };
  for (const auto& word : words) {
    const std::string text = espeak_text(word);
    const Synthesis s = synthesize(text);
    std::vector<MoraTiming> t;
    try {
      t = map_phonemes(word, s.phonemes, s.audio.duration());
    } catch (const Error& e) {
      FAIL() << text << ": " << e.what();
    }
    ASSERT_EQ(t.size(), word.size());
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_LE(t[k].start, t[k].vowel_start) << text << " " << k;
      EXPECT_LE(t[k].vowel_start, t[k].end) << text << " " << k;
      if (k) {
        EXPECT_GE(t[k].start, t[k - 1].end - 1e-9) << text << " " << k;
      }
      if (word[k].kind != "pause") {
        EXPECT_GT(t[k].end - t[k].start, 0.02) << text << " " << k;
      }
    }
  }
}
