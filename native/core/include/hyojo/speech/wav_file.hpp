// WAV files in and out: any common PCM depth (8, 16, 24, 32 bit) or float (32, 64 bit), any
// rate, mono or several channels (averaged to one, as a recording's channels carry one voice).
#pragma once
#include <string>

#include "hyojo/speech/audio.hpp"

namespace hyojo::speech {

// Reads `path`; hyojo::Error names the file and the field at fault (not RIFF/WAVE, no fmt or
// data chunk, an unsupported format code or bit depth, no samples).
Audio read_wav(const std::string& path);

// Writes 16-bit mono PCM atomically (clipping to [-1, 1]).
void write_wav(const std::string& path, const AudioView& audio);

}  // namespace hyojo::speech
