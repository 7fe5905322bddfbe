// Japanese speech from espeak-ng's formant synthesiser, with the time each phoneme starts.
#pragma once
#include <string>
#include <vector>

#include "hyojo/speech/audio.hpp"

namespace hyojo::speech {

struct VoiceOptions {
  std::string voice = "ja";  // espeak-ng voice name; a variant is added as "ja+f2"
  int rate = 175;            // words per minute (espeak-ng's own default)
  int pitch = 50;            // 0-100 (espeak-ng's own default 50)
};

// One phoneme as espeak-ng names it (its mnemonics: "k", "t_s\\", "_j", "a", "N\\", "_:").
struct PhonemeEvent {
  std::string name;
  double start = 0.0;  // seconds from the start of the audio
};

struct Synthesis {
  Audio audio;
  std::vector<PhonemeEvent> phonemes;
};

// Speaks `text` (UTF-8; Hyojo passes kana) synchronously. espeak-ng keeps one global engine,
// so calls are serialised. hyojo::Error when the voice is missing or nothing was spoken.
Synthesis synthesize(const std::string& text, const VoiceOptions& options = {});

}  // namespace hyojo::speech
