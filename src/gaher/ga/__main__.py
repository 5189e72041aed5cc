"""``python -m gaher.ga ...``, the same as ``gaher ga ...``."""

import sys

from gaher.ga.cli import main

sys.exit(main())
