"""``python -m casadi_model`` is the ``casadi-model`` command."""

import sys

from .cli import main

sys.exit(main())
