import sys

from gaher.cli import main

sys.exit(main())
