#!/usr/bin/env python3
"""The four FMUs in fmusim (Reference-FMUs v0.0.39, the reference FMI importer) against FMPy: movesim.fmusim's cases.

Usage:
    .venv/bin/python scripts/fmusim_check.py --fmusim PATH   (or FMUSIM=PATH)
"""

import sys

from movesim.fmusim import main

if __name__ == "__main__":
    sys.exit(main())
