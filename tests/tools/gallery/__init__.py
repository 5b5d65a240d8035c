"""Tests of lightmodel/tools/gallery/."""
