// Mel-frequency cepstral coefficients: the spectral envelope of each short frame of speech,
// which is what the aligner compares between a recording and a synthetic rendering.
#pragma once
#include <Eigen/Core>

#include "hyojo/speech/audio.hpp"

namespace hyojo::speech {

struct MfccOptions {
  double window = 0.025;   // seconds: 25 ms holds two or three pitch periods of a voice
  double hop = 0.010;      // seconds between frames: the aligner's time step
  int mel_bands = 40;
  int coefficients = 13;   // c0 (loudness) .. c12
  double low_hz = 60.0;
  double high_hz = 7600.0;  // below 8 kHz, so 16 kHz recordings and 48 kHz ones see the same band
};

struct Features {
  Eigen::MatrixXf mfcc;         // frames x coefficients
  Eigen::VectorXf energy_db;    // frames: each frame's power in dB (for finding silence)
  double hop = 0.010;
  double window = 0.025;

  // The time of frame k's centre.
  double time_of(double k) const { return k * hop + 0.5 * window; }
};

// Any sample rate: the window and filters are laid out in seconds and hertz, so features of the
// same sound at 16, 22.05, 44.1 or 48 kHz agree. hyojo::Error when the audio is shorter than a window.
Features mfcc(const AudioView& audio, const MfccOptions& options = {});

}  // namespace hyojo::speech
