"""``python -m epiplan``: the epiplan command line."""

import sys

from epiplan.cli import main

sys.exit(main())
