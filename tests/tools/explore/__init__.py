"""Tests of lightmodel/tools/explore/."""
