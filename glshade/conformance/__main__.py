"""``python -m glshade.conformance``: reproduce PyTorch3D's reference images."""
import sys

from glshade.conformance.pytorch3d import main

sys.exit(main())
