// Mono audio as the speech stage passes it around: float samples in [-1, 1] and their rate.
#pragma once
#include <cstddef>
#include <vector>

namespace hyojo::speech {

// Samples someone else owns (a numpy array, an Audio): the analysis reads them without a copy.
struct AudioView {
  const float* data = nullptr;
  size_t size = 0;
  int sample_rate = 0;

  double duration() const { return sample_rate > 0 ? double(size) / sample_rate : 0.0; }
};

struct Audio {
  std::vector<float> samples;
  int sample_rate = 0;

  double duration() const { return view().duration(); }
  AudioView view() const { return {samples.data(), samples.size(), sample_rate}; }
};

}  // namespace hyojo::speech
