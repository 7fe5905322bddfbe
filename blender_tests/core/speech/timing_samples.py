"""Timing inputs the speech tests share: アメ、キッテ？ as a VOICEVOX audio_query, and phoneme labels."""


def mora(text, consonant, vowel, vowel_length, consonant_length=None, pitch=5.5):
    return {"text": text, "consonant": consonant, "consonant_length": consonant_length,
            "vowel": vowel, "vowel_length": vowel_length, "pitch": pitch}


# アメ、キッテ？ as VOICEVOX would answer /audio_query (lengths picked to be easy to add up)
QUERY = {
    "accent_phrases": [
        {"moras": [mora("ア", None, "a", 0.1), mora("メ", "m", "e", 0.1, 0.05)], "accent": 1,
         "pause_mora": mora("、", None, "pau", 0.2, pitch=0.0), "is_interrogative": False},
        {"moras": [mora("キ", "k", "I", 0.04, 0.06, pitch=0.0), mora("ッ", None, "cl", 0.08, pitch=0.0),
                   mora("テ", "t", "e", 0.1, 0.04)], "accent": 1, "pause_mora": None, "is_interrogative": True},
    ],
    "speedScale": 2.0, "pitchScale": 0.0, "intonationScale": 1.0, "volumeScale": 1.0,
    "prePhonemeLength": 0.1, "postPhonemeLength": 0.2, "pauseLength": None, "pauseLengthScale": 1.0,
    "outputSamplingRate": 24000, "outputStereo": False, "kana": "ア'メ、キッテ？",
}

LAB_SECONDS = """\
0.0000000 0.1000000 silB
0.1000000 0.1500000 a
0.1500000 0.2000000 m
0.2000000 0.3000000 e
0.3000000 0.3500000 sp
0.3500000 0.4000000 ky
0.4000000 0.5000000 o:
0.5000000 0.5500000 q
0.5500000 0.6000000 p
0.6000000 0.7000000 a
0.7000000 0.7500000 N
0.7500000 0.9000000 silE
"""
