"""Tests of hyojo.core.scan, one file per module."""
