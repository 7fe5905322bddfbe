// espeak-ng phonemes -> morae: a table of what espeak-ng says for each kind of mora, and the
// morae it cannot be mapped to.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/speech/mora_mapping.hpp"

using namespace hyojo;
using namespace hyojo::speech;

namespace {

std::vector<PhonemeEvent> said(std::initializer_list<std::pair<const char*, double>> list) {
  std::vector<PhonemeEvent> out;
  for (const auto& [name, ms] : list) out.push_back({name, ms / 1000.0});
  return out;
}

}  // namespace

// Each row: morae as Hyojo reads them, the phonemes espeak-ng 1.51 gave for espeak_text(morae)
// (start in ms), and the expected (start, vowel start, end) of each mora in ms.
struct Row {
  const char* what;
  std::vector<MoraSpec> morae;
  std::vector<PhonemeEvent> phonemes;
  double end_ms;
  std::vector<std::array<double, 3>> expected;
};

TEST(MoraMapping, TableOfEspeakReadings) {
  const std::vector<Row> rows = {
      {"だいがく: cv, vowel, trailing pause phonemes",
       {{"ダ", "cv", "d", "a"}, {"イ", "vowel", "", "i"}, {"ガ", "cv", "g", "a"}, {"ク", "cv", "k", "u"}},
       said({{"d", 12}, {"a", 30}, {"i", 102}, {"g", 163}, {"a", 216}, {"k", 373}, {"u", 419}, {"_:", 533}, {"_", 540}}),
       540,
       {{{12, 30, 102}}, {{102, 102, 163}}, {{163, 216, 373}}, {{373, 419, 533}}}},
      {"きゃ: onset k with palatal glide _j",
       {{"キャ", "cv", "ky", "a"}},
       said({{"k", 38}, {"_j", 84}, {"a", 151}, {"_:", 220}}), 230,
       {{{38, 151, 220}}}},
      {"りゃ: an echoed vowel belongs to the mora",
       {{"リャ", "cv", "ry", "a"}},
       said({{"r`", 0}, {"_j", 63}, {"a", 150}, {"a", 235}, {"_:", 359}}), 366,
       {{{0, 150, 359}}}},
      {"りょ: espeak-ng glides through an a, part of the onset",
       {{"リョ", "cv", "ry", "o"}},
       said({{"r`", 0}, {"_j", 63}, {"a", 150}, {"o", 235}, {"_:", 350}}), 357,
       {{{0, 235, 350}}}},
      {"こんにちは: ん as n before に",
       {{"コ", "cv", "k", "o"}, {"ン", "hatsuon", "", ""}, {"ニ", "cv", "n", "i"}, {"チ", "cv", "ch", "i"},
        {"ハ", "cv", "h", "a"}},
       said({{"k", 38}, {"o", 84}, {"n", 154}, {"n", 221}, {"i", 276}, {"t_s\\", 352}, {"i", 419}, {"h", 566},
             {"a", 628}, {"_:", 744}}), 894,
       {{{38, 84, 154}}, {{154, 154, 221}}, {{221, 276, 352}}, {{352, 419, 566}}, {{566, 628, 744}}}},
      {"さんぽ: ん as a nasal vowel",
       {{"サ", "cv", "s", "a"}, {"ン", "hatsuon", "", ""}, {"ポ", "cv", "p", "o"}},
       said({{"s", 906}, {"a", 979}, {"u~", 1049}, {"p", 1259}, {"o", 1291}, {"_:", 1443}}), 1744,
       {{{906, 979, 1049}}, {{1049, 1049, 1259}}, {{1259, 1291, 1443}}}},
      {"がっこう: ッ as a held k",
       {{"ガ", "cv", "g", "a"}, {"ッ", "sokuon", "", ""}, {"コ", "cv", "k", "o"}, {"ウ", "vowel", "", "u"}},
       said({{"g", 1757}, {"a", 1775}, {"k", 1870}, {"k", 1965}, {"o", 2011}, {"u", 2127}, {"_:", 2250}}), 2400,
       {{{1757, 1775, 1870}}, {{1870, 1870, 1965}}, {{1965, 2011, 2127}}, {{2127, 2127, 2250}}}},
      {"いっぱい: ッ before p said as h",
       {{"イ", "vowel", "", "i"}, {"ッ", "sokuon", "", ""}, {"パ", "cv", "p", "a"}, {"イ", "vowel", "", "i"}},
       said({{"i", 0}, {"h", 71}, {"p", 155}, {"a", 188}, {"i", 307}, {"_:", 424}}), 431,
       {{{0, 0, 71}}, {{71, 71, 155}}, {{155, 188, 307}}, {{307, 307, 424}}}},
      {"あっ: ッ as a glottal stop",
       {{"ア", "vowel", "", "a"}, {"ッ", "sokuon", "", ""}},
       said({{"a", 0}, {"?", 199}, {"_:", 219}}), 226,
       {{{0, 0, 199}}, {{199, 199, 219}}}},
      {"おかあさん: か and あ said as one long a, shared",
       {{"オ", "vowel", "", "o"}, {"カ", "cv", "k", "a"}, {"ア", "vowel", "", "a"}, {"サ", "cv", "s", "a"},
        {"ン", "hatsuon", "", ""}},
       said({{"o", 3065}, {"k", 3175}, {"a", 3221}, {"s", 3391}, {"a", 3463}, {"N\\", 3548}, {"_:", 3622}}), 3772,
       {{{3065, 3065, 3175}}, {{3175, 3221, 3306}}, {{3306, 3306, 3391}}, {{3391, 3463, 3548}},
        {{3548, 3548, 3622}}}},
      {"あ、い: a pause mora takes espeak-ng's pause",
       {{"ア", "vowel", "", "a"}, {"、", "pause", "", ""}, {"イ", "vowel", "", "i"}},
       said({{"a", 0}, {"_:", 193}, {"_", 343}, {"i", 343}, {"_:", 534}}), 541,
       {{{0, 0, 193}}, {{193, 193, 343}}, {{343, 343, 534}}}},
      {"ふ ひ し じ: the onsets espeak-ng says differently from their romaji",
       {{"フ", "cv", "f", "u"}, {"ヒ", "cv", "h", "i"}, {"シ", "cv", "sh", "i"}, {"ジ", "cv", "j", "i"}},
       said({{"p\\", 11}, {"u", 87}, {"C", 157}, {"i", 225}, {"s\\", 256}, {"i", 329}, {"d_z\\", 400}, {"i", 450}}),
       500,
       {{{11, 87, 157}}, {{157, 225, 256}}, {{256, 329, 400}}, {{400, 450, 500}}}},
  };
  for (const Row& row : rows) {
    const auto timing = map_phonemes(row.morae, row.phonemes, row.end_ms / 1000.0);
    ASSERT_EQ(timing.size(), row.expected.size()) << row.what;
    for (size_t k = 0; k < timing.size(); ++k) {
      EXPECT_NEAR(timing[k].start * 1000, row.expected[k][0], 1e-6) << row.what << " mora " << k;
      EXPECT_NEAR(timing[k].vowel_start * 1000, row.expected[k][1], 1e-6) << row.what << " mora " << k;
      EXPECT_NEAR(timing[k].end * 1000, row.expected[k][2], 1e-6) << row.what << " mora " << k;
    }
  }
}

TEST(MoraMapping, AMoraThatCannotBeMappedIsAnErrorNamingIt) {
  // espeak-ng switched to English for a character it could not read ("(en)" then English phonemes)
  const std::vector<MoraSpec> morae = {{"ス", "cv", "s", "u"}, {"ー", "long", "", "u"}, {"カ", "cv", "k", "a"}};
  const auto phonemes = said({{"s", 11}, {"u", 84}, {"_:", 224}, {"(en)", 279}, {"dZ", 310}, {"a", 339}});
  try {
    map_phonemes(morae, phonemes, 0.5);
    FAIL() << "mapped English phonemes to カ";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mora 2 'カ'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(en)"), std::string::npos) << e.what();
  }
  // a k where the table says ち is t_s\ (ch)
  EXPECT_THROW(map_phonemes({{"チ", "cv", "ch", "i"}}, said({{"k", 0}, {"i", 50}}), 0.1), Error);
  // the vowel is wrong
  EXPECT_THROW(map_phonemes({{"カ", "cv", "k", "a"}}, said({{"k", 0}, {"o", 50}}), 0.1), Error);
  // nothing left for a mora
  EXPECT_THROW(map_phonemes({{"カ", "cv", "k", "a"}, {"ン", "hatsuon", "", ""}}, said({{"k", 0}, {"a", 50}}), 0.1),
               Error);
}

TEST(MoraMapping, EveryOnsetHasATableEntry) {
  for (const char* onset : {"k", "ky", "kw", "g", "gy", "gw", "s", "sh", "z", "j", "t", "ty", "ch", "ts", "d", "dy",
                            "n", "ny", "h", "hy", "f", "fy", "b", "by", "v", "p", "py", "m", "my", "y", "r", "ry",
                            "w"})
    EXPECT_FALSE(onset_phonemes(onset).empty()) << onset;
  EXPECT_TRUE(onset_phonemes("q").empty());
}

TEST(MoraMapping, LongVowelsAreSpeltAsTheirVowel) {
  const std::vector<MoraSpec> morae = {{"コ", "cv", "k", "o"}, {"ー", "long", "", "o"}, {" ", "pause", "", ""},
                                       {"ス", "cv", "s", "u"}, {"ィ", "cv", "s", "i"}, {"ー", "long", "", "i"},
                                       {"。", "pause", "", ""}};
  EXPECT_EQ(espeak_text(morae), "コオ スィイ。");
}
