#include "hyojo/speech/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/speech/banded_dtw.hpp"

namespace hyojo::speech {
namespace {

// Frames this far (dB) below the loudest 5% count as floor even in digital silence, so the faint
// ringing before a resampled file's first sound is not taken for speech.
constexpr float kDynamicRangeDb = 60.0f;
// Speech starts where the level rises a quarter of the way from the floor to the loud end: at
// 20 dB SNR that is about 5 dB over the noise, in a clean recording 45 dB under the loudest frames.
constexpr float kSpeechShare = 0.25f;
constexpr int kSpeechRunFrames = 4;  // 40 ms at the 10 ms hop: shorter than any mora

float percentile(std::vector<float> v, double q) {
  const size_t k = std::min(v.size() - 1, size_t(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

// Each coefficient to zero mean and unit spread over the speech, so a louder microphone or another
// voice's timbre shifts nothing (cepstral mean and variance normalisation).
Eigen::MatrixXf normalised(const Eigen::MatrixXf& x) {
  const Eigen::RowVectorXf mean = x.colwise().mean();
  Eigen::MatrixXf centred = x.rowwise() - mean;
  const Eigen::RowVectorXf spread = (centred.colwise().squaredNorm() / float(x.rows())).cwiseSqrt().cwiseMax(1e-6f);
  return centred.array().rowwise() / spread.array();
}

struct Speech {
  Eigen::MatrixXf features;
  int first = 0;
};

Speech speech_of(const Features& f, const AlignOptions& o, const char* what) {
  const auto [first, last] = speech_frames(f.energy_db);
  const int margin = int(std::lround(o.margin / f.hop));
  if (first < 0 || (last - first + 1) * f.hop < o.min_speech)
    throw Error(std::string("no speech found in the ") + what + " (it is silent, or as loud throughout as noise)");
  const int a = std::max(0, first - margin), b = std::min(int(f.mfcc.rows()) - 1, last + margin);
  return {normalised(f.mfcc.middleRows(a, b - a + 1)), a};
}

// Recording frame (fractional) paired with each synthetic frame: the mean of the path's rows there.
std::vector<double> recording_frame_of(const DtwPath& path, int synthetic_frames) {
  std::vector<double> sum(synthetic_frames, 0.0), count(synthetic_frames, 0.0);
  for (const auto& [i, j] : path.steps) sum[j] += i, count[j] += 1;
  for (int j = 0; j < synthetic_frames; ++j) sum[j] /= count[j];
  return sum;
}

}  // namespace

std::pair<int, int> speech_frames(const Eigen::VectorXf& energy_db) {
  if (energy_db.size() == 0) return {-1, -1};
  std::vector<float> e(energy_db.data(), energy_db.data() + energy_db.size());
  const float loud = percentile(e, 0.95);
  for (float& x : e) x = std::max(x, loud - kDynamicRangeDb);
  const float floor = percentile(e, 0.05);
  if (loud - floor < 10.0f) return {-1, -1};  // no frame stands 10 dB above the rest: no speech
  const float threshold = floor + kSpeechShare * (loud - floor);
  // speech is a run of loud frames; a click or a gust of noise is shorter
  int first = -1, last = -1, run = 0;
  for (int k = 0; k < int(e.size()); ++k) {
    run = e[k] > threshold ? run + 1 : 0;
    if (run == kSpeechRunFrames) {
      if (first < 0) first = k - kSpeechRunFrames + 1;
      last = k;
    } else if (run > kSpeechRunFrames) {
      last = k;
    }
  }
  return {first, last};
}

Alignment align_to_synthetic(const AudioView& recording, const AudioView& synthetic, const std::vector<double>& synthetic_times,
                             const AlignOptions& o) {
  // The rendering starts and ends on speech (espeak-ng's first phoneme is at 0-40 ms); padded with
  // silence it is trimmed like a recording, so both keep the same margin before the first sound.
  const size_t pad = size_t(std::lround((o.margin + o.mfcc.window) * synthetic.sample_rate));
  std::vector<float> padded(pad, 0.0f);
  padded.insert(padded.end(), synthetic.data, synthetic.data + synthetic.size);
  padded.resize(padded.size() + pad, 0.0f);
  const double shift = double(pad) / synthetic.sample_rate;
  const Features rec_f = mfcc(recording, o.mfcc), syn_f = mfcc({padded.data(), padded.size(), synthetic.sample_rate}, o.mfcc);
  const Speech rec = speech_of(rec_f, o, "recording"), syn = speech_of(syn_f, o, "synthetic rendering");
  const double rec_len = rec.features.rows() * o.mfcc.hop, syn_len = syn.features.rows() * o.mfcc.hop;
  const double ratio = rec_len / syn_len;
  if (ratio > o.max_length_ratio || ratio < 1.0 / o.max_length_ratio) {
    char why[200];
    std::snprintf(why, sizeof why, "the recording's speech lasts %.2f s, the text said by espeak-ng %.2f s: "
                  "more than %.1f times apart, so they cannot be the same line", rec_len, syn_len, o.max_length_ratio);
    throw Error(why);
  }
  const DtwPath path = banded_dtw(rec.features, syn.features, o.radius);
  Alignment out;
  out.cost = path.mean_cost;
  // The baseline: the same warping against the rendering played backwards, which has the same
  // sounds in the wrong order. A recording of the text warps far better forwards; another line, or
  // noise, warps about as badly either way.
  out.baseline = banded_dtw(rec.features, syn.features.colwise().reverse(), o.radius).mean_cost;
  out.confidence = 1.0 - out.cost / out.baseline;
  out.cells = path.cells;
  out.speech_start = rec_f.time_of(rec.first);
  out.speech_end = rec_f.time_of(rec.first + rec.features.rows() - 1);
  if (out.confidence < o.min_confidence) {
    char why[200];
    std::snprintf(why, sizeof why, "the recording does not match the text: alignment confidence %.2f is below "
                  "%.2f (warping cost %.2f against %.2f for unrelated sounds)", out.confidence, o.min_confidence,
                  out.cost, out.baseline);
    throw Error(why);
  }
  const int m = int(syn.features.rows());
  const std::vector<double> rec_frame = recording_frame_of(path, m);
  for (double t : synthetic_times) {
    // the synthetic time as a (fractional) frame of its trimmed speech, then along the path
    const double f = (t + shift - 0.5 * o.mfcc.window) / o.mfcc.hop - syn.first;
    double r;
    if (f <= 0) r = rec_frame[0] + f;
    else if (f >= m - 1) r = rec_frame[m - 1] + (f - (m - 1));
    else {
      const int j = int(f);
      r = rec_frame[j] + (f - j) * (rec_frame[j + 1] - rec_frame[j]);
    }
    out.times.push_back(std::max(0.0, rec_f.time_of(r + rec.first)));
  }
  return out;
}

}  // namespace hyojo::speech
