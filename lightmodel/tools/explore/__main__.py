"""``python -m lightmodel.tools.explore``: the same as ``lightmodel explore``."""

import sys

from . import main

sys.exit(main())
