"""``python -m glshade.brdf``."""
import sys

from glshade.brdf.command import main

sys.exit(main(prog="python -m glshade.brdf"))
