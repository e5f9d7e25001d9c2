# Everything sets itself up: the first target that needs Python creates .venv with the pinned
# packages of requirements.txt and installs pysim itself into it (editable, with its console
# script .venv/bin/pysim).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PYSIM  := $(VENV)/bin/pysim
STAMP  := $(VENV)/.installed

.PHONY: run test test-fast modelica fmu system-packages bench venv clean

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

venv: $(STAMP)

## make run: the paper's cart: static torques, thresholds, Table II and the figures into out/
run: $(STAMP)
	$(PYSIM) run --out out

# the suite on two worker processes (pytest-xdist), a test file's tests on one worker (they share
# its module-scoped set-up); TEST_WORKERS=0 runs it in this process.  The 15 slowest tests are listed
# at the end (what to make cheaper when the suite grows).
TEST_WORKERS ?= 2
PYTEST := $(PY) -m pytest -q -n $(TEST_WORKERS) --dist loadfile --durations=15

## make test: the full test suite (includes the Modelica checks of make modelica and the FMUs)
test: $(STAMP) fmu
	$(PYTEST)

## make test-fast: the suite without the end-to-end runs marked slow
test-fast: $(STAMP) fmu
	$(PYTEST) -m "not slow"

## make modelica: the Modelica library with rumoca: compile, balance, examples vs references and vs CasADi
modelica: $(STAMP)
	$(PYSIM) modelica check
	$(PY) -m pytest -q tests/modelica

## make fmu: FMI 3.0 (ME + CS) and FMI 2.0 (CS + ME) FMUs (cart, free-wheel cart, forklift) into fmu/build/ (only
## those whose sources changed or whose file is damaged: pysim fmu build --force rebuilds all), then fmpy's validator;
## and the three native climb libraries (paper, drive, free-wheel: the same C solver and model code) into fmu/build/native/
fmu: $(STAMP) system-packages
	$(PYSIM) fmu build
	$(PYSIM) fmu validate
	$(PY) -c "from pysim.native import build; [print(build.build(which=w)) for w in ('paper', 'drive', 'free')]"

## make system-packages: mingw-w64, wine, TBB, libtidy for the Windows DLLs, the importer and validator tests
## (apt-get as root when missing; else those tests skip with the reason)
system-packages:
	@sh tools/system-packages.sh

## make bench: timings against a scipy baseline measured in the same run (JSON on stdout)
bench: $(STAMP)
	@$(PYSIM) bench --json

clean:
	rm -rf out .pytest_cache fmu/build
