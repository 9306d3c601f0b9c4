# Two entry points, both self-installing into .venv:
#   make run   installs the project and runs the main job: the HTML report of every validation and
#              of UH-60A counter 8534 on the three formulations, results/report/index.html
#   make test  installs the project with its test extra (and, when missing, Debian's chromium and
#              chromedriver for the report's browser test) and runs the test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
OUT    ?= results

.PHONY: run test validate install clean browser

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

install: $(VENV)/.installed

run: install
	$(BIN)/rotor-exudyn report --out $(OUT)/report

# The report's browser test drives Debian's chromium through chromedriver.
browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
	  echo "installing Debian's chromium and chromium-driver for the browser test"; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null 2>&1 || \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null; } || \
	  { echo "could not install chromium and chromium-driver (needs root and Debian's package sources)"; exit 1; }; \
	fi

test: install browser
	$(BIN)/python -m pytest -q

clean:
	rm -rf $(VENV) $(OUT) build *.egg-info

validate: install
	$(BIN)/rotor-exudyn validate all --out $(OUT)/validation --json $(OUT)/validation/validation.json
