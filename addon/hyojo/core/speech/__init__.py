"""Speech: Japanese text to morae (kana, morae), their timing (timing, script), and the mouth plan
that turns timed morae into per-frame expression weights (mouth_plan)."""
