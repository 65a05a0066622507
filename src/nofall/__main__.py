"""``python -m nofall ...``: the same command line as the ``nofall`` console script."""

import sys

from nofall.cli import main

sys.exit(main())
