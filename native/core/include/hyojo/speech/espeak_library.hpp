// espeak-ng, opened at run time (dlopen) rather than linked: the add-on zip must run in Blenders
// on Linuxes without it (its NEEDED list names only glibc and the zip's own files), and a missing
// espeak-ng is then one clear error when a voice is asked for, not a module that cannot load.
#pragma once
#include <espeak-ng/speak_lib.h>

namespace hyojo::speech {

// The espeak-ng functions Hyojo calls, resolved from libespeak-ng.so.1 on first use.
struct EspeakLibrary {
  decltype(&espeak_Initialize) initialize = nullptr;
  decltype(&espeak_SetVoiceByName) set_voice_by_name = nullptr;
  decltype(&espeak_SetParameter) set_parameter = nullptr;
  decltype(&espeak_SetSynthCallback) set_synth_callback = nullptr;
  decltype(&espeak_Synth) synth = nullptr;
  decltype(&espeak_Synchronize) synchronize = nullptr;
};

// The library, loaded once; hyojo::Error naming the package to install when it is not there.
const EspeakLibrary& espeak_library();

}  // namespace hyojo::speech
