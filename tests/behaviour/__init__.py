"""Behaviour across modules: drop-in conformance, lifecycle, scale, extremes, fuzzing, browsers, the tour."""
