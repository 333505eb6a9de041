# casadi-model: reproduce the paper's tables and figures into results/, and test.
# On a fresh machine `make reproduce` and `make test` are all the set-up there is: each creates
# .venv with python3 -m venv if missing and installs the project into it.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
CLI := $(VENV)/bin/casadi-model
STAMP := $(VENV)/.installed

SOURCES := $(wildcard casadi_model/*.py casadi_model/studies/*.py)
PUMPS := $(wildcard studies/pumps/*.yaml)
STUDIES := $(basename $(notdir $(wildcard studies/*.yaml)))
SUMMARIES := $(addprefix results/,$(addsuffix /summary.json,$(STUDIES)))

.PHONY: reproduce test venv clean-results golden bench report $(STUDIES)

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[test]'
	@touch $@

reproduce: $(SUMMARIES)

# One target per study: results/<study>/summary.json from studies/<study>.yaml.
results/%/summary.json: studies/%.yaml $(PUMPS) $(SOURCES) $(STAMP)
	$(CLI) run $< --out results/$*

$(STUDIES): %: results/%/summary.json

test: $(STAMP)
	$(PY) -m pytest -q

clean-results:
	rm -rf results/*/
