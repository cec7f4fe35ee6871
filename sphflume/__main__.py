"""`python -m sphflume ...` is the `sphflume` command."""

import sys

from .cli import main

sys.exit(main())
