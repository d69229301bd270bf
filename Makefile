# Two entry points on a fresh machine: `make sitl` and `make test`. Both create .venv on first use.
PY ?= python3
VENV := .venv
STAMP := $(VENV)/.installed

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e ".[test,sweep]"
	$(VENV)/bin/pip install -q --no-deps "MAVProxy>=1.8"   # headless use needs none of its GUI deps
	touch $(STAMP)

.PHONY: install sitl test
install: $(STAMP)

sitl: $(STAMP)
	$(VENV)/bin/seaslug sitl $(ARGS)

test: $(STAMP)
	$(VENV)/bin/python -m pytest -q
