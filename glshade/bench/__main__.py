"""``python -m glshade.bench``: the speed benchmark and its report."""
import sys

from glshade.bench.report import main

sys.exit(main())
