"""The scene files bundled with lightmodel (``lightmodel render --example NAME``), shipped as ``lightmodel.examples``.

Each ``NAME.toml`` is a scene file of ``lightmodel render`` (see :mod:`lightmodel.scenefile`);
:func:`lightmodel.scenefile.bundled_scenes` lists them.
"""
