"""Tests of hyojo.core.fit, one file per module."""
