"""``python -m del_core``: the del-check command line."""

import sys

from del_core.cli.check import main

sys.exit(main())
