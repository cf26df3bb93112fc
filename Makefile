# The two commands a newcomer types: `make fly` and `make test`.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: setup fly test lint bench baselines clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	# test-only reference engine; it pins numpy<2 in its metadata but runs on numpy 2
	$(PY) -m pip install -q --no-deps 'pyfuzzylite==8.0.6'
	touch $(STAMP)

fly: $(STAMP)
	$(VENV)/bin/hexafz fly

lint: $(STAMP)
	$(VENV)/bin/ruff check hexafz tests bench
	$(VENV)/bin/mypy

test: lint
	$(VENV)/bin/hexafz check --strict fz/
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) bench/run.py

# regenerate the surface baselines of fz/ after a deliberate change to a set
baselines: $(STAMP)
	for c in stabX stabY stabZ stab_yaw hnav; do \
	  $(VENV)/bin/hexafz surface fz/HexaPlus_r_$$c.fz --exact --resolution 41 -o fz/surfaces/$$c.csv; \
	done

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .mypy_cache .ruff_cache
