"""Length units the files may declare, in millimetres per unit."""
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0}
