"""``python3 -m freecad_cagd COMMAND ...``: the headless command line (see DESIGN.md)."""
import sys

from freecad_cagd.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
