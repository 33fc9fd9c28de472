"""``python -m hybridsim.cli``: the ``hybridsim`` command."""
import sys

from . import main

sys.exit(main())
