// WAV files: every common depth and channel count reads back as the mono signal written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hyojo/error.hpp"
#include "hyojo/speech/wav_file.hpp"

using namespace hyojo;
using namespace hyojo::speech;

namespace {

std::string tmp(const std::string& name) {
  const std::string dir = std::string(HYOJO_TEST_TMPDIR) + "/wav";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

void put(std::string& s, uint32_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) s.push_back(char((v >> (8 * k)) & 0xFF));
}

// A WAV file written by hand: `channels` copies of a ramp, `format` 1 (PCM) or 3 (float).
std::string hand_written(const std::string& name, int format, int bits, int channels, int rate, int frames) {
  std::string data;
  for (int i = 0; i < frames; ++i) {
    const double x = -0.5 + double(i) / frames;  // -0.5 .. 0.5
    for (int c = 0; c < channels; ++c) {
      const double v = x + (c % 2 ? 0.1 : -0.1) * (channels % 2 ? 0 : 1);  // pairs average to the ramp
      if (format == 3 && bits == 32) {
        float f = float(v);
        uint32_t u;
        std::memcpy(&u, &f, 4);
        put(data, u, 4);
      } else if (bits == 8) {
        put(data, uint32_t(std::lround(v * 127 + 128)), 1);
      } else {
        const double scale = std::pow(2.0, bits - 1) - 1;
        put(data, uint32_t(int32_t(std::lround(v * scale))), bits / 8);
      }
    }
  }
  std::string f = "RIFF";
  put(f, 4 + 8 + 16 + 8 + 4 + 8 + uint32_t(data.size()), 4);
  f += "WAVEfmt ";
  put(f, 16, 4);
  put(f, format, 2);
  put(f, channels, 2);
  put(f, rate, 4);
  put(f, rate * channels * bits / 8, 4);
  put(f, channels * bits / 8, 2);
  put(f, bits, 2);
  f += "LIST";  // a chunk readers must skip
  put(f, 4, 4);
  f += "INFO";
  f += "data";
  put(f, uint32_t(data.size()), 4);
  f += data;
  const std::string path = tmp(name);
  std::ofstream(path, std::ios::binary) << f;
  return path;
}

}  // namespace

TEST(WavFile, WritesAndReadsSixteenBitMono) {
  Audio a{{0.0f, 0.5f, -0.5f, 1.0f, -1.0f, 2.0f}, 16000};
  write_wav(tmp("mono.wav"), a.view());
  const Audio b = read_wav(tmp("mono.wav"));
  EXPECT_EQ(b.sample_rate, 16000);
  ASSERT_EQ(b.samples.size(), a.samples.size());
  for (size_t i = 0; i < 5; ++i) EXPECT_NEAR(b.samples[i], a.samples[i], 1e-4);
  EXPECT_NEAR(b.samples[5], 1.0f, 1e-4);  // clipped
}

TEST(WavFile, ReadsEveryCommonDepthAndAveragesChannels) {
  const struct { int format, bits, channels, rate; } cases[] = {
      {1, 8, 1, 8000}, {1, 16, 2, 44100}, {1, 24, 2, 48000}, {1, 32, 1, 96000}, {3, 32, 6, 22050}};
  for (const auto& c : cases) {
    const std::string name = "f" + std::to_string(c.format) + "_" + std::to_string(c.bits) + "_" +
                             std::to_string(c.channels) + ".wav";
    const Audio a = read_wav(hand_written(name, c.format, c.bits, c.channels, c.rate, 100));
    EXPECT_EQ(a.sample_rate, c.rate) << name;
    ASSERT_EQ(a.samples.size(), 100u) << name;
    EXPECT_NEAR(a.samples[0], -0.5, 0.01) << name;
    EXPECT_NEAR(a.samples[75], 0.25, 0.01) << name;
  }
}

TEST(WavFile, BadFilesNameTheFileAndTheField) {
  const std::string text = tmp("not.wav");
  std::ofstream(text) << "hello, this is no audio";
  try {
    read_wav(text);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not.wav: not a WAV file"), std::string::npos) << e.what();
  }
  const std::string adpcm = hand_written("adpcm.wav", 2, 16, 1, 8000, 10);
  try {
    read_wav(adpcm);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("format code 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_wav(tmp("missing.wav")), Error);
}
