# Two entry points, both self-installing into .venv:
#   make run   installs the project and runs the main job (UH-60A counter 8534, multibody blade)
#   make test  installs the project with its test extra and runs the test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= results

.PHONY: run test validate install clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

install: $(VENV)/.installed

run: install
	$(BIN)/rotor-exudyn run --out $(OUT)/uh60a_c8534

test: install
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) $(OUT) build *.egg-info

validate: install
	$(BIN)/rotor-exudyn validate all --out $(OUT)/validation --json $(OUT)/validation/validation.json
