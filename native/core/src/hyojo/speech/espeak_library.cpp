#include "hyojo/speech/espeak_library.hpp"

#include <dlfcn.h>

#include <string>

#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

constexpr const char* kSoname = "libespeak-ng.so.1";

template <typename Function>
void resolve(void* handle, const char* name, Function& out) {
  out = reinterpret_cast<Function>(dlsym(handle, name));
  if (!out) throw Error(std::string(kSoname) + " has no " + name + "; espeak-ng 1.49 or later is needed");
}

EspeakLibrary load() {
  // RTLD_LOCAL: its symbols stay its own, whatever else the process (Blender) has loaded.
  void* handle = dlopen(kSoname, RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw Error(std::string("espeak-ng is not installed (") + kSoname +
                " not found); install your distribution's espeak-ng package (Debian/Ubuntu: apt install espeak-ng)");
  EspeakLibrary library;
  resolve(handle, "espeak_Initialize", library.initialize);
  resolve(handle, "espeak_SetVoiceByName", library.set_voice_by_name);
  resolve(handle, "espeak_SetParameter", library.set_parameter);
  resolve(handle, "espeak_SetSynthCallback", library.set_synth_callback);
  resolve(handle, "espeak_Synth", library.synth);
  resolve(handle, "espeak_Synchronize", library.synchronize);
  return library;  // the handle stays open for the life of the process
}

}  // namespace

const EspeakLibrary& espeak_library() {
  static const EspeakLibrary library = load();  // a failed load throws, and is tried again next call
  return library;
}

}  // namespace hyojo::speech
