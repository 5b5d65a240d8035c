"""Tests of lightmodel/backends/."""
