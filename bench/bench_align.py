"""Lip sync to a recording, measured on test signals whose truth is known (espeak-ng at other
rates, pitches, voices, after silence, in room noise, resampled), and its speed per minute of audio.

/usr/bin/python3 bench/bench_align.py [--write-docs] [--minutes 1,2,5]
Prints per condition the median and 95th-percentile mora-boundary error over five sentences,
whether every recording of another sentence was refused, and the alignment time, the process's peak memory
per length of audio; --write-docs puts both tables into docs/speech.md.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import write_docs_section  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402
from hyojo.core.speech import known_signals, recording, voice  # noqa: E402
from hyojo.core.speech.morae import text_to_morae  # noqa: E402

MS = 1000.0
SECONDS_PER_MINUTE = 60.0


def accuracy_rows():
    rows = []
    for condition in known_signals.CONDITIONS:
        errors, confidences = [], []
        for k, text in enumerate(known_signals.SENTENCES):
            morae = text_to_morae(text)
            samples, rate, truth = known_signals.make_recording(morae, condition, seed=k)
            timeline, report = recording.align_samples(samples, rate, morae)
            errors.extend(np.abs(known_signals.starts(timeline) - truth))
            confidences.append(report["confidence"])
        rows.append((condition.name, len(errors), MS * np.median(errors), MS * np.percentile(errors, 95),
                     MS * np.max(errors), min(confidences)))
        print("%-55s n=%3d median %5.1f ms  p95 %5.1f ms  max %5.1f ms  lowest confidence %.2f" % rows[-1],
              flush=True)
    return rows


def mismatch_rows():
    """Every sentence's recording against every other sentence's text: how many are refused."""
    refused, total, best = 0, 0, -1.0
    for a in known_signals.SENTENCES:
        samples, rate, _ = known_signals.make_recording(text_to_morae(a), known_signals.CONDITIONS[1])
        for b in known_signals.SENTENCES:
            if a == b:
                continue
            total += 1
            try:
                _, report = recording.align_samples(samples, rate, text_to_morae(b), min_confidence=-10)
                best = max(best, report["confidence"])
                refused += report["confidence"] < recording.MIN_CONFIDENCE
            except HyojoError:
                refused += 1
    print("another sentence: %d of %d refused (highest confidence %.2f)" % (refused, total, best))
    return refused, total, best


def speed_row(minutes, folder):
    """Align a recording of about `minutes` of speech (espeak-ng at 150 words a minute, the five
    sentences over and over as one line, 1 s of silence, 20 dB room noise, 16 kHz), read from a
    WAV in a fresh process so its peak memory is that of reading and aligning the file."""
    text = "。".join(known_signals.SENTENCES)
    single = voice.speak_text(text, rate=150).duration
    line = "。".join([text] * max(1, int(round(minutes * SECONDS_PER_MINUTE / single))))
    condition = known_signals.Condition("long", rate=150, lead=1.0, snr_db=20.0, sample_rate=16000)
    samples, rate, truth = known_signals.make_recording(text_to_morae(line), condition)
    wav = os.path.join(folder, "long_%g.wav" % minutes)
    voice.write_wav(wav, samples, rate)
    code = ("import sys; sys.path.insert(0, %r)\n"
            "from bench_align import time_alignment; print(*time_alignment(%r, %r))"
            % (os.path.dirname(os.path.abspath(__file__)), wav, line))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    found = np.array([float(x) for x in out[2:]])
    errors = np.abs(found - truth)
    return len(samples) / rate, float(out[0]), float(out[1]), MS * np.median(errors), MS * np.percentile(errors, 95)


def peak_megabytes():
    """This process's resident high-water mark (VmHWM; ru_maxrss would count the parent's too,
    since Linux carries it across exec)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def time_alignment(wav, line):
    """(alignment seconds, the process's peak MB, found boundaries...) for the WAV, text included."""
    morae = text_to_morae(line)
    samples, rate = voice.read_wav(wav)
    t = time.perf_counter()
    timeline, _ = recording.align_samples(samples, rate, morae)
    elapsed = time.perf_counter() - t
    peak = peak_megabytes()  # Python, numpy, the WAV and the reference rendering included
    return [elapsed, peak] + list(known_signals.starts(timeline))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write-docs", action="store_true")
    p.add_argument("--minutes", default="1,2,5")
    args = p.parse_args()
    rows = accuracy_rows()
    refused, total, best = mismatch_rows()
    speeds = []
    with tempfile.TemporaryDirectory() as folder:
        for minutes in [float(m) for m in args.minutes.split(",") if m]:
            speeds.append(speed_row(minutes, folder))
            print("%.0f s of audio aligned in %.2f s (%.2f s per minute of audio), process peak %.0f MB, "
                  "median error %.1f ms, p95 %.1f ms" % (speeds[-1][:2] + (speeds[-1][1] / speeds[-1][0] *
                                                         SECONDS_PER_MINUTE,) + speeds[-1][2:]), flush=True)
    if args.write_docs:
        lines = ["| test recording (5 sentences, 18-26 morae each) | boundaries | median error | 95th percentile "
                 "| worst | lowest confidence |", "|---|---|---|---|---|---|"]
        lines += ["| %s | %d | %.1f ms | %.1f ms | %.1f ms | %.2f |" % row for row in rows]
        lines += ["", "A recording of another of the five sentences was refused in %d of %d pairings (the highest "
                  "confidence among them %.2f; the bar is %.2f)." % (refused, total, best, recording.MIN_CONFIDENCE),
                  "", "| audio (one line, 20 dB noise, 16 kHz) | alignment time | per minute of audio | process's peak "
                  "memory | median error | 95th percentile |", "|---|---|---|---|---|---|"]
        lines += ["| %.0f s | %.2f s | %.2f s | %.0f MB | %.1f ms | %.1f ms |"
                  % (a, e, e / a * SECONDS_PER_MINUTE, m, med, p95) for a, e, m, med, p95 in speeds]
        write_docs_section("bench-align", lines, doc="speech.md")


if __name__ == "__main__":
    main()
