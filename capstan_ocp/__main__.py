"""``python -m capstan_ocp``: the command line."""
from .cli import run

run()
