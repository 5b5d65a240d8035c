"""``python -m lightmodel.tools.bench``: the same as ``lightmodel bench``."""

import sys

from .cli import main

sys.exit(main())
