# Everything sets itself up: the first target that needs Python creates .venv with pinned packages.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: run test modelica fmu bench venv clean

$(STAMP): requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $(STAMP)

venv: $(STAMP)

## make run: the paper's cart: static torques, thresholds, Table II and the figures into out/
run: $(STAMP)
	$(PY) -m pysim run --out out

## make test: the full test suite (includes the Modelica checks of make modelica and the FMUs)
test: $(STAMP) fmu
	$(PY) -m pytest -q

## make modelica: the Modelica library with rumoca: compile, balance, examples vs references and vs CasADi
modelica: $(STAMP)
	$(PY) -m pysim modelica check
	$(PY) -m pytest -q tests/test_modelica.py tests/test_modelica_library.py

## make fmu: FMI 3.0 (ME + CS) and FMI 2.0 (CS + ME) FMUs into fmu/build/, then fmpy's validator
fmu: $(STAMP)
	$(PY) -m pysim fmu build
	$(PY) -m pysim fmu validate

## make bench: timings against a scipy baseline measured in the same run (JSON on stdout)
bench: $(STAMP)
	$(PY) -m pysim bench --json

clean:
	rm -rf out .pytest_cache fmu/build
