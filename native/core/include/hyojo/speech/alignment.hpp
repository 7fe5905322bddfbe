// Forced alignment of a recording to a synthetic rendering of the same text (the method of the
// aeneas aligner): MFCCs of both, time warping between them, and the rendering's known mora
// times carried over to the recording along the warping path.
#pragma once
#include <vector>

#include "hyojo/speech/audio.hpp"
#include "hyojo/speech/mfcc.hpp"

namespace hyojo::speech {

struct AlignOptions {
  MfccOptions mfcc;
  int radius = 24;                // frames of slack around the coarse path at each level
  double margin = 0.05;           // seconds kept around the speech when trimming silence
  double min_speech = 0.15;       // seconds: less than this is "no speech"
  double max_length_ratio = 3.0;  // recording speech / synthetic speech, either way round
  double min_confidence = 0.0;    // refuse a worse match (see Alignment::confidence)
};

struct Alignment {
  std::vector<double> times;      // the synthetic times, carried into the recording (seconds)
  double speech_start = 0.0, speech_end = 0.0;  // the recording's speech, silence trimmed
  double cost = 0.0;              // mean distance along the warping path
  double baseline = 0.0;          // the same against the rendering played backwards
  double confidence = 0.0;        // 1 - cost / baseline: near 0 when the order of sounds does not match
  size_t cells = 0;               // warping cells evaluated
};

// The first and last frame of speech in `energy_db` (frames above the quiet floor plus a share of
// the range up to the loud end); {-1, -1} when nothing stands out.
std::pair<int, int> speech_frames(const Eigen::VectorXf& energy_db);

// Aligns `recording` to `synthetic` and maps `synthetic_times` into the recording. hyojo::Error
// (saying why) when the recording has no speech, its speech is far longer or shorter than the
// synthetic one, or the match's confidence is below options.min_confidence.
Alignment align_to_synthetic(const AudioView& recording, const AudioView& synthetic, const std::vector<double>& synthetic_times,
                             const AlignOptions& options = {});

}  // namespace hyojo::speech
