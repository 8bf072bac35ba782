# CAGD Sections & Offsets -- build, install, demo and tests on Debian 12 (as root).
PY        := /usr/bin/python3
FCDATA    := $(HOME)/.local/share/FreeCAD
MODDIR    := $(FCDATA)/Mod
PKGDIR    := $(FCDATA)/AdditionalPythonPackages
LINK      := $(MODDIR)/CAGD_SectionsOffsets
BINDIR    ?= /usr/local/bin
LAUNCHER  := $(BINDIR)/cagd
PYPI_PKGS := python-flint==0.9.0
DEMO_OUT  := demo-output

.PHONY: core-deps deps install demo screenshots test test-core lint bench clean

# what the core needs (numpy, scipy, sympy, python-flint, pytest, pyflakes): no FreeCAD
core-deps:
	@$(PY) -c "import pytest, numpy, scipy, sympy, pyflakes" 2>/dev/null \
	  || (apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y \
	       python3-pytest python3-pip python3-numpy python3-scipy python3-sympy python3-pyflakes)
	@$(PY) -m pip --version >/dev/null 2>&1 || (apt-get update && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y python3-pip)
	@PYTHONPATH=$(PKGDIR) $(PY) -c "import flint" 2>/dev/null || (mkdir -p $(PKGDIR) && \
	  $(PY) -m pip install --disable-pip-version-check --no-warn-script-location \
	    --target $(PKGDIR) $(PYPI_PKGS))

deps: core-deps
	@command -v freecadcmd >/dev/null && command -v xvfb-run >/dev/null \
	  || (apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y freecad xvfb)

install: deps
	@mkdir -p $(MODDIR)
	@ln -sfn $(CURDIR) $(LINK)
	@echo "CAGD workbench linked: $(LINK) -> $(CURDIR)"
	@mkdir -p $(BINDIR)
	@printf '#!/bin/sh\n# cagd: the CAGD Sections & Offsets command line (installed by make install)\nPYTHONPATH="%s$${PYTHONPATH:+:$$PYTHONPATH}" exec %s -m freecad_cagd "$$@"\n' \
	  "$(LINK)" "$(PY)" > $(LAUNCHER).tmp && chmod 755 $(LAUNCHER).tmp && mv $(LAUNCHER).tmp $(LAUNCHER)
	@echo "command line installed: $(LAUNCHER)"

demo: install
	$(PY) -m freecad_cagd.demo $(DEMO_OUT)

# the README's GUI pictures (docs/images/gui-*.png), rendered by the real FreeCAD GUI under Xvfb
screenshots: install
	$(PY) -m freecad_cagd.screenshots docs/images

# lint (pyflakes), the core tests with FreeCAD and Qt blocked, then everything else
test: install lint test-core
	$(PY) -m pytest -q -p no:cacheprovider --ignore=tests/core tests

test-core: core-deps
	$(PY) tests/core/run_core.py

lint: core-deps
	$(PY) tests/lint.py

bench: install
	for b in benchmarks/bench_*.py; do $(PY) $$b || exit 1; done

clean:
	rm -rf $(DEMO_OUT) .pytest_cache
