"""The tests of lightmodel (layout: tests/README.md)."""
