"""Tests of hyojo.core.speech, one file per module."""
