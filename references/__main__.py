"""``python -m references SCENE.toml ...`` -- the same as ``sphv reference``."""
import sys

from .cli import run

sys.exit(run())
