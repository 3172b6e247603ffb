"""``python -m excavator``: the command line."""

import sys

from excavator.cli import main

sys.exit(main())
