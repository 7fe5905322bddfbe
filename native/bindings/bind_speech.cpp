// Speech bindings: espeak-ng's voice with mora timing, WAV files, and alignment to a recording.
#include <pybind11/stl.h>

#include "hyojo/speech/alignment.hpp"
#include "hyojo/speech/espeak_voice.hpp"
#include "hyojo/speech/mora_mapping.hpp"
#include "hyojo/speech/wav_file.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;
using namespace hyojo::speech;

namespace {

// Python passes morae as (text, kind, consonant, vowel) tuples.
std::vector<MoraSpec> mora_specs(const std::vector<std::tuple<std::string, std::string, std::string, std::string>>& in) {
  std::vector<MoraSpec> out;
  for (const auto& [text, kind, consonant, vowel] : in) out.push_back({text, kind, consonant, vowel});
  return out;
}

AudioView view_of(const CArray<float>& samples, int rate) {
  return {samples.data(), size_t(samples.size()), rate};
}

py::list timings_list(const std::vector<MoraTiming>& timings) {
  py::list out;
  for (const auto& t : timings) out.append(py::make_tuple(t.start, t.vowel_start, t.end));
  return out;
}

}  // namespace

void bind_speech(py::module_& m) {
  options_class<VoiceOptions>(m, "VoiceOptions", "espeak-ng voice: voice name (ja, ja+f2), rate (words/min), pitch 0-100")
      .def_readwrite("voice", &VoiceOptions::voice)
      .def_readwrite("rate", &VoiceOptions::rate)
      .def_readwrite("pitch", &VoiceOptions::pitch);
  options_class<AlignOptions>(m, "AlignOptions", "alignment of a recording to a synthetic rendering")
      .def_readwrite("radius", &AlignOptions::radius)
      .def_readwrite("margin", &AlignOptions::margin)
      .def_readwrite("min_speech", &AlignOptions::min_speech)
      .def_readwrite("max_length_ratio", &AlignOptions::max_length_ratio)
      .def_readwrite("min_confidence", &AlignOptions::min_confidence);

  m.def("espeak_text", [](const std::vector<std::tuple<std::string, std::string, std::string, std::string>>& morae) {
    return espeak_text(mora_specs(morae));
  }, py::arg("morae"), "The kana espeak-ng is given for morae [(text, kind, consonant, vowel)].");
  m.def("synthesize", [](const std::string& text, const VoiceOptions& options) {
    Synthesis s;
    {
      py::gil_scoped_release release;
      s = synthesize(text, options);
    }
    py::list phonemes;
    for (const auto& p : s.phonemes) phonemes.append(py::make_tuple(p.name, p.start));
    const int rate = s.audio.sample_rate;
    return py::make_tuple(vector_to_numpy(std::move(s.audio.samples)), rate, phonemes);
  }, py::arg("text"), py::arg("options") = VoiceOptions(),
     "espeak-ng speaks text: (samples float32, sample_rate, [(phoneme, start seconds)]).");
  m.def("map_phonemes", [](const std::vector<std::tuple<std::string, std::string, std::string, std::string>>& morae,
                           const std::vector<std::pair<std::string, double>>& phonemes, double end) {
    std::vector<PhonemeEvent> events;
    for (const auto& [name, start] : phonemes) events.push_back({name, start});
    return timings_list(map_phonemes(mora_specs(morae), events, end));
  }, py::arg("morae"), py::arg("phonemes"), py::arg("end"),
     "espeak-ng phonemes [(name, start)] grouped into morae: [(start, vowel_start, end)].");
  m.def("speak_morae", [](const std::vector<std::tuple<std::string, std::string, std::string, std::string>>& morae,
                          const VoiceOptions& options) {
    const std::vector<MoraSpec> specs = mora_specs(morae);
    Synthesis s;
    std::vector<MoraTiming> timings;
    {
      py::gil_scoped_release release;
      s = synthesize(espeak_text(specs), options);
      timings = map_phonemes(specs, s.phonemes, s.audio.duration());
    }
    const int rate = s.audio.sample_rate;
    return py::make_tuple(vector_to_numpy(std::move(s.audio.samples)), rate, timings_list(timings));
  }, py::arg("morae"), py::arg("options") = VoiceOptions(),
     "Speak morae with espeak-ng: (samples float32, sample_rate, [(start, vowel_start, end)] per mora).");
  m.def("read_wav", [](const std::string& path) {
    Audio a;
    {
      py::gil_scoped_release release;
      a = read_wav(path);
    }
    const int rate = a.sample_rate;
    return py::make_tuple(vector_to_numpy(std::move(a.samples)), rate);
  }, py::arg("path"), "A WAV file as (mono float32 samples, sample_rate); channels are averaged.");
  m.def("write_wav", [](const std::string& path, const CArray<float>& samples, int rate) {
    py::gil_scoped_release release;
    write_wav(path, view_of(samples, rate));
  }, py::arg("path"), py::arg("samples"), py::arg("sample_rate"), "Write 16-bit mono PCM WAV, atomically.");
  m.def("align_to_synthetic", [](const CArray<float>& recording, int recording_rate, const CArray<float>& synthetic,
                                 int synthetic_rate, const std::vector<double>& times, const AlignOptions& options) {
    Alignment a;
    {
      py::gil_scoped_release release;
      a = align_to_synthetic(view_of(recording, recording_rate), view_of(synthetic, synthetic_rate), times, options);
    }
    py::dict out;
    out["times"] = a.times;
    out["speech_start"] = a.speech_start;
    out["speech_end"] = a.speech_end;
    out["cost"] = a.cost;
    out["baseline"] = a.baseline;
    out["confidence"] = a.confidence;
    out["cells"] = a.cells;
    return out;
  }, py::arg("recording"), py::arg("recording_rate"), py::arg("synthetic"), py::arg("synthetic_rate"),
     py::arg("times"), py::arg("options") = AlignOptions(),
     "Carry synthetic times into a recording of the same text: dict times, speech_start/end, cost, baseline, "
     "confidence, cells.");
}
