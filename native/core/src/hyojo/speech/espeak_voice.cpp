#include "hyojo/speech/espeak_voice.hpp"

#include "hyojo/speech/espeak_library.hpp"

#include <cstring>
#include <mutex>

#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

constexpr double kSecondsPerMs = 1e-3;

// espeak-ng is one engine per process (its state is global in the library), so one lock guards
// it and it is initialised once, on the first call.
std::mutex& engine_lock() {
  static std::mutex lock;
  return lock;
}

int engine_rate() {
  static const int rate = [] {
    // DONT_EXIT: a missing data folder is an error code here, not an exit() of the whole process.
    const int r = espeak_library().initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                    espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    return r;
  }();
  if (rate <= 0)
    throw Error("espeak-ng did not start (its data folder is missing?); install the Debian package espeak-ng");
  return rate;
}

int collect(short* wav, int count, espeak_EVENT* events) {
  auto* out = static_cast<Synthesis*>(events->user_data);
  if (wav && count > 0) {
    for (int i = 0; i < count; ++i) out->audio.samples.push_back(wav[i] / 32768.0f);
  }
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_PHONEME)
      out->phonemes.push_back({std::string(e->id.string, ::strnlen(e->id.string, sizeof(e->id.string))),
                               e->audio_position * kSecondsPerMs});
  }
  return 0;
}

}  // namespace

Synthesis synthesize(const std::string& text, const VoiceOptions& options) {
  std::lock_guard<std::mutex> guard(engine_lock());
  const EspeakLibrary& espeak = espeak_library();
  Synthesis out;
  out.audio.sample_rate = engine_rate();
  if (espeak.set_voice_by_name(options.voice.c_str()) != EE_OK)
    throw Error("espeak-ng has no voice '" + options.voice + "' (try ja, or a variant such as ja+f2, ja+m3)");
  if (options.rate < espeakRATE_MINIMUM || options.rate > espeakRATE_MAXIMUM)
    throw Error("voice rate " + std::to_string(options.rate) + " words per minute is outside espeak-ng's " +
                std::to_string(espeakRATE_MINIMUM) + "-" + std::to_string(espeakRATE_MAXIMUM));
  if (options.pitch < 0 || options.pitch > 100)
    throw Error("voice pitch " + std::to_string(options.pitch) + " is outside 0-100");
  espeak.set_parameter(espeakRATE, options.rate, 0);
  espeak.set_parameter(espeakPITCH, options.pitch, 0);
  espeak.set_synth_callback(collect);
  const espeak_ERROR status = espeak.synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8,
                                           nullptr, &out);
  espeak.synchronize();
  if (status != EE_OK) throw Error("espeak-ng could not speak the text (error " + std::to_string(status) + ")");
  if (out.audio.samples.empty() || out.phonemes.empty())
    throw Error("espeak-ng spoke nothing for the text '" + text + "'");
  return out;
}

}  // namespace hyojo::speech
