"""Tools users run: applications built on the library (``lightmodel explore``, ...)."""
