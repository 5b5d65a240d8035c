"""Helpers and oracles shared by the tests: not test modules (pytest collects only their doctests)."""
