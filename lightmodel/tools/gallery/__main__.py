"""``python -m lightmodel.tools.gallery``: the same as ``lightmodel gallery``."""

import sys

from .cli import main

sys.exit(main())
