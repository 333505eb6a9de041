# casadi-model: reproduce the paper's tables and figures into results/, and test.
# On a fresh machine `make reproduce` and `make test` are all the set-up there is: each creates
# .venv with python3 -m venv if missing and installs the project into it.
#
#   make reproduce      every study (one folder per studies/*.yaml) + results/report.md, metadata.json
#   make <study>        one study, e.g. `make baseline_modal` (also fig7, table2: see below)
#   make fig7 table2    the studies whose `reproduces:` names that paper artefact
#   make report         results/report.md and results/metadata.json from results/ only
#   make golden         rerun every study and rewrite the golden record results/ as it comes out
#   make test           the test suite (CI runs this)
#   make bench          results/benchmarks.csv (timings; not part of reproduce)
#   make fresh-clone    time `make reproduce` in a fresh clone of HEAD and check git status stays clean
#   make clean-results  remove the study folders, report.md and metadata.json (benchmarks.csv stays)
#
# `make -j2 reproduce` is safe: each study writes only its own folder, through a scratch folder
# that is swapped in atomically once complete. A rerun keeps every results file that agrees with
# the committed one within the golden tolerances (casadi_model/golden.py), so timing fields do not
# churn git status; `make golden` takes every file as regenerated.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
CLI := $(VENV)/bin/casadi-model
STAMP := $(VENV)/.installed

# Sources a study result depends on (the report and golden-record code do not change results).
SOURCES := $(filter-out casadi_model/report.py casadi_model/golden.py,\
             $(wildcard casadi_model/*.py casadi_model/studies/*.py casadi_model/notes/*.py))
PUMPS := $(wildcard studies/pumps/*.yaml)
STUDIES := $(basename $(notdir $(wildcard studies/*.yaml)))
SUMMARIES := $(addprefix results/,$(addsuffix /summary.json,$(STUDIES)))
REPORT := results/report.md results/metadata.json

.PHONY: reproduce test venv clean-results golden bench report fresh-clone FORCE $(STUDIES)

venv: $(STAMP)

$(STAMP): pyproject.toml requirements.lock
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -c requirements.lock -e '.[test]'
	@touch $@

reproduce: $(REPORT)

# One target per study: results/<study>/summary.json from studies/<study>.yaml. The run goes to a
# scratch folder (results/.tmp-*, git-ignored); golden.py adopt then swaps in the files that
# changed beyond tolerance (all of them with GOLDEN=1) and leaves the rest untouched.
results/%/summary.json: studies/%.yaml $(PUMPS) $(SOURCES) $(STAMP) $(if $(GOLDEN),FORCE)
	@rm -rf results/.tmp-run-$*
	$(CLI) run $< --out results/.tmp-run-$*
	$(PY) -m casadi_model.golden adopt results/.tmp-run-$* results/$* $(if $(GOLDEN),--force)

$(STUDIES): %: results/%/summary.json

# Paper artefacts by name (fig5 ... fig14, table1, table2): the studies whose `reproduces:` names it.
# (A study of the same name, e.g. studies/table2.yaml, keeps its name as its own target.)
ARTEFACTS := $(filter-out $(STUDIES),$(addprefix fig,5 6 7 8 9 10 11 12 13 14) table1 table2)
.PHONY: $(ARTEFACTS)
$(ARTEFACTS): $(STAMP)
	@studies="$$($(PY) -m casadi_model.report studies-for $@)" || \
	  { echo "no study reproduces $@ yet (no studies/*.yaml names it in reproduces:)"; exit 1; }; \
	  $(MAKE) --no-print-directory $$(printf 'results/%s/summary.json ' $$studies)

# The report reads results/ only; it depends on every study and on its own code.
$(REPORT) &: $(SUMMARIES) casadi_model/report.py casadi_model/paper.py $(PUMPS) $(STAMP)
	$(CLI) report

report: $(STAMP)
	$(CLI) report

golden: $(STAMP)
	$(MAKE) --no-print-directory GOLDEN=1 reproduce

test: $(STAMP)
	$(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/run_all.py

# Cold timing: clone HEAD into a scratch folder, time `make reproduce` there (venv creation
# included), then require `git status` to be clean. Only committed files take part.
FRESH := $(or $(TMPDIR),/tmp)/casadi-model-fresh-clone
fresh-clone:
	rm -rf $(FRESH) && git clone --quiet . $(FRESH)
	cd $(FRESH) && start=$$(date +%s%N) && $(MAKE) --no-print-directory reproduce >make.log 2>&1 \
	  || { tail -20 make.log; exit 1; }; \
	  end=$$(date +%s%N); rm -f make.log; \
	  echo "fresh clone: make reproduce took $$(( (end - start) / 1000000 )) ms"; \
	  status="$$(git status --porcelain --untracked-files=all -- . ':!.venv')"; \
	  if [ -n "$$status" ]; then echo "git status NOT clean after make reproduce:"; \
	    echo "$$status"; exit 1; else echo "git status clean after make reproduce"; fi

clean-results:
	rm -rf results/*/ results/.tmp-* results/.old-* results/report.md results/metadata.json

FORCE:
