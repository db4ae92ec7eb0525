# Two commands on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test install clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	@# Byte-compile the checkout as a non-editable `pip install .` does, so that no run
	@# compiles it again (where PYTHONDONTWRITEBYTECODE is set, every run would).
	$(BIN)/python -m compileall -q bt_arbrain sim skills
	touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/arbrain run "build a pyramid" --scene pyramid-irregular --seed 0 --show-tree

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -n 2 tests

clean:
	rm -rf $(VENV) build *.egg-info
