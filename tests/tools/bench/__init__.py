"""Tests of lightmodel/tools/bench/."""
