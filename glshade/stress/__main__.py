"""``python -m glshade.stress``: the numerical-stability suite."""
import sys

from glshade.stress.suite import main

sys.exit(main())
