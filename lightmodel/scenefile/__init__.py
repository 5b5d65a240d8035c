"""Scene files (TOML): a package since this commit; its one module, :mod:`lightmodel.scenefile.load`, splits by job next."""

from .load import *  # noqa: F403
from .load import _VERTEX_BOUNDS, _ZOOM, LogRecords, __all__, __doc__, _CapturedStderr, drawn_mask, read_and_reduce  # noqa: F401
