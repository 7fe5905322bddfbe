#include "hyojo/speech/mora_mapping.hpp"

#include <algorithm>
#include <map>

#include "hyojo/error.hpp"

namespace hyojo::speech {
namespace {

// espeak-ng's Japanese phonemes (its ja phoneme table, X-SAMPA-like mnemonics) that each Hyojo
// onset may begin with. ふ is a bilabial fricative p\; ひ a palatal C; し じ ち alveolo-palatal.
const std::map<std::string, std::vector<std::string>>& onset_table() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"k", {"k"}},         {"ky", {"k"}},        {"kw", {"k"}},       {"g", {"g", "N"}},   {"gy", {"g"}},
      {"gw", {"g"}},        {"s", {"s"}},         {"sh", {"s\\"}},     {"sy", {"s\\"}},     {"z", {"z", "d_z"}},
      {"zy", {"d_z\\"}},    {"j", {"d_z\\", "z\\"}}, {"t", {"t"}},     {"ty", {"t"}},       {"ch", {"t_s\\"}},
      {"ts", {"t_s"}},      {"d", {"d"}},         {"dy", {"d"}},       {"n", {"n", "n^"}},  {"ny", {"n", "n^"}},
      {"h", {"h", "C", "p\\"}}, {"hy", {"C", "h"}}, {"f", {"p\\", "f"}}, {"fy", {"p\\", "f"}}, {"b", {"b"}},
      {"by", {"b"}},        {"v", {"v", "b"}},    {"vy", {"v", "b"}},  {"p", {"p"}},        {"py", {"p"}},
      {"m", {"m"}},         {"my", {"m"}},        {"y", {"j"}},        {"r", {"r`", "r", "4"}},
      {"ry", {"r`", "r", "4"}}, {"w", {"w"}}};
  return table;
}

enum class Sound { Pause, Vowel, NasalVowel, Nasal, Consonant };

Sound sound_of(const std::string& p) {
  if (p.empty() || (p[0] == '_' && p != "_j" && p != "_w")) return Sound::Pause;
  if (p.back() == '~') return Sound::NasalVowel;
  if (std::string("aiueo").find(p[0]) != std::string::npos) return Sound::Vowel;
  if (p == "N" || p == "N\\" || p == "n" || p == "m" || p == "n^") return Sound::Nasal;
  return Sound::Consonant;
}

struct Segment {
  std::string name;
  double start, end;
  Sound sound;
};

class Mapper {
 public:
  Mapper(const std::vector<MoraSpec>& morae, const std::vector<PhonemeEvent>& phonemes, double end)
      : morae_(morae) {
    for (size_t i = 0; i < phonemes.size(); ++i) {
      const double stop = i + 1 < phonemes.size() ? phonemes[i + 1].start : end;
      segments_.push_back({phonemes[i].name, phonemes[i].start, std::max(stop, phonemes[i].start),
                           sound_of(phonemes[i].name)});
    }
  }

  std::vector<MoraTiming> run() {
    for (k_ = 0; k_ < morae_.size(); ++k_) {
      const MoraSpec& m = morae_[k_];
      if (m.kind == "pause") {
        pause();
        continue;
      }
      skip_pauses();
      if (m.kind == "cv") cv(m);
      else if (m.kind == "vowel" || m.kind == "long") vowel(m);
      else if (m.kind == "hatsuon") hatsuon();
      else if (m.kind == "sokuon") sokuon();
      else fail("its kind '" + m.kind + "' is not a mora kind");
    }
    return out_;
  }

 private:
  const Segment* at(size_t i) const { return i < segments_.size() ? &segments_[i] : nullptr; }
  double now() const { return p_ < segments_.size() ? segments_[p_].start : (segments_.empty() ? 0.0 : segments_.back().end); }

  [[noreturn]] void fail(const std::string& why) const {
    const MoraSpec& m = morae_[k_];
    std::string near = p_ < segments_.size() ? " at espeak-ng phoneme '" + segments_[p_].name + "' (" +
                                                   std::to_string(segments_[p_].start) + " s)"
                                             : " after espeak-ng's last phoneme";
    throw Error("mora " + std::to_string(k_) + " '" + m.text + "' cannot be mapped to espeak-ng's phonemes" + near +
                ": " + why);
  }

  void skip_pauses() {
    while (p_ < segments_.size() && segments_[p_].sound == Sound::Pause) ++p_;
  }

  void pause() {
    const double t = now();
    double stop = t;
    while (p_ < segments_.size() && segments_[p_].sound == Sound::Pause) stop = segments_[p_++].end;
    out_.push_back({t, t, stop});
  }

  bool vowel_is(const Segment* s, const std::string& v) const {
    return s && s->sound == Sound::Vowel && !v.empty() && s->name[0] == v[0];
  }

  // The vowel segment at p_ ends mora k_; an echo of the same vowel (espeak-ng says りゃ r` _j a a)
  // belongs to it too, unless the next mora is that vowel itself.
  double take_vowel(const std::string& v) {
    double stop = segments_[p_++].end;
    const MoraSpec* next = k_ + 1 < morae_.size() ? &morae_[k_ + 1] : nullptr;
    const bool next_wants = next && (next->kind == "vowel" || next->kind == "long") && next->vowel == v;
    while (!next_wants && vowel_is(at(p_), v)) stop = segments_[p_++].end;
    return stop;
  }

  void cv(const MoraSpec& m) {
    const auto table = onset_table().find(m.consonant);
    if (table == onset_table().end()) fail("onset '" + m.consonant + "' has no espeak-ng phonemes in the table");
    const Segment* first = at(p_);
    if (!first || (first->sound != Sound::Consonant && first->sound != Sound::Nasal))
      fail("expected its onset '" + m.consonant + "'");
    const auto& allowed = table->second;
    if (std::find(allowed.begin(), allowed.end(), first->name) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail("onset '" + m.consonant + "' is said with " + list);
    }
    const double start = first->start;
    while (at(p_) && (at(p_)->sound == Sound::Consonant || at(p_)->sound == Sound::Nasal)) ++p_;
    // espeak-ng glides into りゅ and りょ through an a (r` _j a u): part of the onset
    if (m.consonant.size() > 1 && m.consonant.back() == 'y' && at(p_) && at(p_)->sound == Sound::Vowel &&
        !vowel_is(at(p_), m.vowel) && vowel_is(at(p_ + 1), m.vowel))
      ++p_;
    if (!vowel_is(at(p_), m.vowel)) fail("expected its vowel '" + m.vowel + "'");
    const double vowel_start = segments_[p_].start;
    out_.push_back({start, vowel_start, take_vowel(m.vowel)});
  }

  void vowel(const MoraSpec& m) {
    if (vowel_is(at(p_), m.vowel)) {
      const double start = segments_[p_].start;
      out_.push_back({start, start, take_vowel(m.vowel)});
      return;
    }
    // espeak-ng said this vowel and the one before as one long vowel: they share it.
    const bool merged = k_ > 0 && !out_.empty() && morae_[k_ - 1].vowel == m.vowel && morae_[k_ - 1].kind != "pause";
    if (!merged) fail("expected the vowel '" + m.vowel + "'");
    const double mid = 0.5 * (out_.back().vowel_start + out_.back().end), end = out_.back().end;
    out_.back().end = mid;
    out_.push_back({mid, mid, end});
  }

  void hatsuon() {
    const Segment* s = at(p_);
    if (!s || (s->sound != Sound::Nasal && s->sound != Sound::NasalVowel)) fail("expected a nasal (N, n, m or a nasal vowel)");
    ++p_;
    out_.push_back({s->start, s->start, s->end});
  }

  // ッ: espeak-ng holds a consonant before the next onset (k k, t t_s\ for っち, h p for っぱ), or
  // ends on a glottal stop (?).
  void sokuon() {
    const Segment* s = at(p_);
    const Segment* next = at(p_ + 1);
    const bool held = s && s->sound == Sound::Consonant && next &&
                      (next->sound == Sound::Consonant || next->sound == Sound::Nasal);
    if (!(held || (s && s->name == "?"))) fail("expected a held consonant or a glottal stop");
    ++p_;
    out_.push_back({s->start, s->start, s->end});
  }

  const std::vector<MoraSpec>& morae_;
  std::vector<Segment> segments_;
  std::vector<MoraTiming> out_;
  size_t k_ = 0, p_ = 0;
};

const std::map<char, std::string>& vowel_kana() {
  static const std::map<char, std::string> kana = {{'a', "ア"}, {'i', "イ"}, {'u', "ウ"}, {'e', "エ"}, {'o', "オ"}};
  return kana;
}

}  // namespace

std::vector<std::string> onset_phonemes(const std::string& consonant) {
  const auto it = onset_table().find(consonant);
  return it == onset_table().end() ? std::vector<std::string>{} : it->second;
}

std::string espeak_text(const std::vector<MoraSpec>& morae) {
  std::string text;
  for (const MoraSpec& m : morae) {
    if (m.kind == "long") {
      const auto it = m.vowel.empty() ? vowel_kana().end() : vowel_kana().find(m.vowel[0]);
      if (it == vowel_kana().end()) throw Error("long mora '" + m.text + "' has no vowel");
      text += it->second;
    } else {
      text += m.text;  // a pause's text is 、 。 or a space, which espeak-ng pauses at too
    }
  }
  return text;
}

std::vector<MoraTiming> map_phonemes(const std::vector<MoraSpec>& morae, const std::vector<PhonemeEvent>& phonemes,
                                     double end) {
  return Mapper(morae, phonemes, end).run();
}

}  // namespace hyojo::speech
