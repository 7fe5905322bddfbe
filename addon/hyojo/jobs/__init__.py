"""Scripts that headless Blender runs for bin/hyojo (one job per process)."""
