// espeak-ng's phonemes grouped into Hyojo's morae: when each mora, and its vowel, starts and ends.
#pragma once
#include <string>
#include <vector>

#include "hyojo/speech/espeak_voice.hpp"

namespace hyojo::speech {

// A mora as Hyojo's reader makes it (core/speech/morae.py): katakana text, kind (vowel, cv,
// hatsuon, sokuon, long, pause), onset ("" for none; k, sh, ky, ...) and vowel (a i u e o or "").
struct MoraSpec {
  std::string text, kind, consonant, vowel;
};

struct MoraTiming {
  double start = 0.0, vowel_start = 0.0, end = 0.0;
};

// The kana espeak-ng is given for `morae`: each mora's text, ー spelt as its vowel's kana (espeak-ng
// reads a ー after ン or a small kana as the English words "Japanese letter"), pauses as 、 。 or
// a space, so every mora of Hyojo's reading is said as Hyojo counts it.
std::string espeak_text(const std::vector<MoraSpec>& morae);

// Groups `phonemes` (as synthesize() returns them for espeak_text(morae)) into one timing per
// mora. `end` is the audio's length. A cv mora takes its onset's phonemes (checked against the
// table of espeak-ng consonants each onset may be said with) and its vowel; ン takes a nasal; ッ
// a held or stopped consonant; a vowel espeak-ng merged with the one before (カア said as one
// long a) is shared between the two morae. hyojo::Error names the mora that cannot be mapped.
std::vector<MoraTiming> map_phonemes(const std::vector<MoraSpec>& morae, const std::vector<PhonemeEvent>& phonemes,
                                     double end);

// The espeak-ng consonants an onset may start with ({} for an onset the table lacks).
std::vector<std::string> onset_phonemes(const std::string& consonant);

}  // namespace hyojo::speech
