"""Shape-key naming presets, so Hyojo's keys drive the VRM add-on and mmd_tools directly."""

PRESETS = {
    # Hyojo's own names.
    "hyojo": {"a": "a", "i": "i", "u": "u", "e": "e", "o": "o", "smile_closed": "smile_closed",
              "smile_open": "smile_open"},
    # VRM 1.0 expression presets: the five visemes; the closed smile is "relaxed", the open one "happy".
    "vrm": {"a": "aa", "i": "ih", "u": "ou", "e": "ee", "o": "oh", "smile_closed": "relaxed",
            "smile_open": "happy"},
    # MMD standard morphs: the vowels, にやり (closed-mouth grin) and ワ (open smiling mouth).
    "mmd": {"a": "あ", "i": "い", "u": "う", "e": "え", "o": "お", "smile_closed": "にやり", "smile_open": "ワ"},
}


def key_names(preset):
    try:
        return PRESETS[preset]
    except KeyError:
        raise ValueError("unknown naming preset %r (use %s)" % (preset, ", ".join(PRESETS))) from None


# The blink key under each preset: VRM's "blink" preset, MMD's まばたき morph.
BLINK_NAMES = {"hyojo": "hyojo_blink", "vrm": "blink", "mmd": "まばたき"}


def blink_key_name(preset):
    key_names(preset)   # the same error for an unknown preset
    return BLINK_NAMES[preset]
