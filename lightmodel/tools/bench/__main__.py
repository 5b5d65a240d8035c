"""``python -m lightmodel.tools.bench [NAME]``: the same as ``lightmodel bench [NAME]``."""

import sys

from .cli import main

sys.exit(main())
