"""``python -m reachgrasp`` entry point."""

import sys

from reachgrasp.cli import main

sys.exit(main())
