"""``python -m capstan_ocp``: the command line."""
import sys

from .cli import main

sys.exit(main())
