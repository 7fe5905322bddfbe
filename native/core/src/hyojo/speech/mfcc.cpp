#include "hyojo/speech/mfcc.hpp"

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <vector>

#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kPreEmphasis = 0.97f;  // flattens speech's falling spectrum so high formants count
constexpr double kPowerFloor = 1e-10;   // -100 dB: the log of digital silence stays finite

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

// Triangular filters, evenly spaced in mel, as (bands x bins) weights on the power spectrum.
Eigen::MatrixXf mel_filters(int bands, int fft_size, int rate, double low, double high) {
  const int bins = fft_size / 2 + 1;
  high = std::min(high, 0.5 * rate);
  std::vector<double> edges(bands + 2);
  for (int b = 0; b < bands + 2; ++b)
    edges[b] = mel_to_hz(hz_to_mel(low) + (hz_to_mel(high) - hz_to_mel(low)) * b / (bands + 1));
  Eigen::MatrixXf w = Eigen::MatrixXf::Zero(bands, bins);
  for (int b = 0; b < bands; ++b) {
    for (int k = 0; k < bins; ++k) {
      const double hz = double(k) * rate / fft_size;
      const double up = (hz - edges[b]) / (edges[b + 1] - edges[b]);
      const double down = (edges[b + 2] - hz) / (edges[b + 2] - edges[b + 1]);
      w(b, k) = float(std::max(0.0, std::min(up, down)));
    }
  }
  return w;
}

}  // namespace

Features mfcc(const AudioView& audio, const MfccOptions& o) {
  const int rate = audio.sample_rate;
  const int window = int(std::lround(o.window * rate));
  const double hop = o.hop * rate;
  const size_t n = audio.size;
  if (rate <= 0 || window < 2 || n < size_t(window))
    throw Error("audio of " + std::to_string(audio.duration()) + " s is too short for one " +
                std::to_string(o.window) + " s analysis window");
  int fft_size = 1;
  while (fft_size < window) fft_size *= 2;
  const int frames = 1 + int((n - window) / hop);
  const Eigen::MatrixXf filters = mel_filters(o.mel_bands, fft_size, rate, o.low_hz, o.high_hz);
  Eigen::VectorXf hamming(window);
  for (int i = 0; i < window; ++i) hamming[i] = float(0.54 - 0.46 * std::cos(2 * kPi * i / (window - 1)));
  // DCT-II rows for the cepstrum, orthonormal so every coefficient has the same scale.
  Eigen::MatrixXf dct(o.coefficients, o.mel_bands);
  for (int c = 0; c < o.coefficients; ++c)
    for (int b = 0; b < o.mel_bands; ++b)
      dct(c, b) = float(std::sqrt((c == 0 ? 1.0 : 2.0) / o.mel_bands) * std::cos(kPi * c * (b + 0.5) / o.mel_bands));

  Features out;
  out.hop = o.hop;
  out.window = o.window;
  out.mfcc.resize(frames, o.coefficients);
  out.energy_db.resize(frames);
  Eigen::FFT<float> fft;
  fft.SetFlag(Eigen::FFT<float>::HalfSpectrum);
  std::vector<float> frame(fft_size, 0.0f);
  std::vector<std::complex<float>> spectrum;
  Eigen::VectorXf power(fft_size / 2 + 1);
  const float* s = audio.data;
  for (int f = 0; f < frames; ++f) {
    const size_t at = size_t(std::lround(f * hop));
    double energy = 0.0;
    for (int i = 0; i < window; ++i) {
      const float x = s[at + i] - (at + i > 0 ? kPreEmphasis * s[at + i - 1] : 0.0f);
      frame[i] = x * hamming[i];
      energy += double(x) * x;  // pre-emphasised: a room's rumble and hum do not count as speech
    }
    fft.fwd(spectrum, frame);
    for (int k = 0; k <= fft_size / 2; ++k) power[k] = std::norm(spectrum[k]) / window;
    // lazyProduct: these products are small, and handing each one to the BLAS (EIGEN_USE_BLAS)
    // costs more in thread wake-ups than the arithmetic.
    Eigen::VectorXf mel = filters.lazyProduct(power).array().max(float(kPowerFloor)).log();
    out.mfcc.row(f) = dct.lazyProduct(mel).transpose();
    out.energy_db[f] = float(10.0 * std::log10(std::max(energy / window, kPowerFloor)));
  }
  return out;
}

}  // namespace hyojo::speech
