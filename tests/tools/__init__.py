"""Tests of lightmodel/tools/."""
