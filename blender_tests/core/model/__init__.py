"""Tests of hyojo.core.model, one file per module."""
