"""``python -m teleop`` runs the command line."""

import sys

from teleop.cli.main import main

sys.exit(main())
