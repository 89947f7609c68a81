"""``python -m glshade``: the ``glshade`` command."""
import sys

from glshade.cli.main import main

sys.exit(main())
