"""The paper's eight expressions: neutral plus the seven the model learns."""

ALL_EXPRESSIONS = ("neutral", "a", "i", "u", "e", "o", "smile_closed", "smile_open")
LEARNT_EXPRESSIONS = ALL_EXPRESSIONS[1:]
