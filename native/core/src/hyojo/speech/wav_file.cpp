#include "hyojo/speech/wav_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "hyojo/atomic_file.hpp"
#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

constexpr uint16_t kFormatPcm = 1;
constexpr uint16_t kFormatFloat = 3;
constexpr uint16_t kFormatExtensible = 0xFFFE;

uint32_t le32(const unsigned char* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t(p[3]) << 24); }
uint16_t le16(const unsigned char* p) { return uint16_t(p[0] | (p[1] << 8)); }

struct Format {
  uint16_t code = 0, channels = 0, bits = 0;
  uint32_t rate = 0;
};

// One sample of `bits` at `p` as a float in [-1, 1].
float sample_at(const unsigned char* p, const Format& f) {
  if (f.code == kFormatFloat) {
    if (f.bits == 32) {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    double v;
    std::memcpy(&v, p, 8);
    return float(v);
  }
  switch (f.bits) {
    case 8: return (int(p[0]) - 128) / 128.0f;  // 8-bit WAV is unsigned
    case 16: return int16_t(le16(p)) / 32768.0f;
    case 24: {
      const int32_t v = p[0] | (p[1] << 8) | (p[2] << 16);
      return (v >= 0x800000 ? v - 0x1000000 : v) / 8388608.0f;
    }
    default: return int32_t(le32(p)) / 2147483648.0f;
  }
}

Format read_format(const unsigned char* p, uint32_t size, const std::string& path) {
  if (size < 16) throw Error(path + ": fmt chunk of " + std::to_string(size) + " bytes is too short");
  Format f;
  f.code = le16(p);
  f.channels = le16(p + 2);
  f.rate = le32(p + 4);
  f.bits = le16(p + 14);
  if (f.code == kFormatExtensible && size >= 26) f.code = le16(p + 24);  // the sub-format's first two bytes
  const bool pcm = f.code == kFormatPcm && (f.bits == 8 || f.bits == 16 || f.bits == 24 || f.bits == 32);
  const bool flt = f.code == kFormatFloat && (f.bits == 32 || f.bits == 64);
  if (!pcm && !flt)
    throw Error(path + ": format code " + std::to_string(f.code) + " with " + std::to_string(f.bits) +
                " bits per sample is not supported (use PCM 8/16/24/32 bit or float 32/64 bit)");
  if (f.channels == 0) throw Error(path + ": fmt chunk says 0 channels");
  if (f.rate < 1000 || f.rate > 768000)
    throw Error(path + ": sample rate " + std::to_string(f.rate) + " Hz is not an audio rate");
  return f;
}

}  // namespace

Audio read_wav(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the WAV file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 12 || std::memcmp(bytes.data(), "RIFF", 4) != 0 || std::memcmp(bytes.data() + 8, "WAVE", 4) != 0)
    throw Error(path + ": not a WAV file (no RIFF/WAVE header)");
  Format format;
  bool have_format = false;
  const unsigned char* data = nullptr;
  size_t data_size = 0;
  for (size_t pos = 12; pos + 8 <= bytes.size();) {
    const uint32_t size = le32(&bytes[pos + 4]);
    const size_t body = pos + 8;
    // A data chunk whose size runs past the end (a recorder stopped early) keeps what is there.
    const size_t avail = std::min<size_t>(size, bytes.size() - body);
    if (std::memcmp(&bytes[pos], "fmt ", 4) == 0) {
      format = read_format(&bytes[body], uint32_t(avail), path);
      have_format = true;
    } else if (std::memcmp(&bytes[pos], "data", 4) == 0) {
      data = &bytes[body];
      data_size = avail;
    }
    pos = body + size + (size & 1);  // chunks are padded to even lengths
  }
  if (!have_format) throw Error(path + ": no fmt chunk");
  if (!data) throw Error(path + ": no data chunk");
  const size_t width = format.bits / 8, frame = width * format.channels;
  const size_t frames = data_size / frame;
  if (frames == 0) throw Error(path + ": the data chunk holds no samples");
  Audio audio;
  audio.sample_rate = int(format.rate);
  audio.samples.resize(frames);
  for (size_t i = 0; i < frames; ++i) {
    float sum = 0.0f;
    for (size_t c = 0; c < format.channels; ++c) sum += sample_at(data + i * frame + c * width, format);
    audio.samples[i] = sum / format.channels;
  }
  return audio;
}

void write_wav(const std::string& path, const AudioView& audio) {
  if (audio.sample_rate <= 0) throw Error(path + ": sample rate must be above 0");
  std::vector<unsigned char> out(44 + 2 * audio.size);
  auto put32 = [&](size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) out[at + k] = (v >> (8 * k)) & 0xFF;
  };
  auto put16 = [&](size_t at, uint16_t v) { out[at] = v & 0xFF, out[at + 1] = v >> 8; };
  const uint32_t data_bytes = uint32_t(2 * audio.size);
  std::memcpy(&out[0], "RIFF", 4);
  put32(4, 36 + data_bytes);
  std::memcpy(&out[8], "WAVEfmt ", 8);
  put32(16, 16);
  put16(20, kFormatPcm);
  put16(22, 1);
  put32(24, uint32_t(audio.sample_rate));
  put32(28, uint32_t(audio.sample_rate) * 2);
  put16(32, 2);
  put16(34, 16);
  std::memcpy(&out[36], "data", 4);
  put32(40, data_bytes);
  for (size_t i = 0; i < audio.size; ++i) {
    const float v = std::clamp(audio.data[i], -1.0f, 1.0f);
    put16(44 + 2 * i, uint16_t(int16_t(std::lround(v * 32767.0f))));
  }
  write_file_atomically(path, [&](std::FILE* f) {
    if (std::fwrite(out.data(), 1, out.size(), f) != out.size()) throw Error(path + ": write failed");
  });
}

}  // namespace hyojo::speech
