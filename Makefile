# Two commands on a fresh machine:  `make run`  (main job)  and  `make test`  (tests).
VENV ?= .venv
PYTHON ?= python3
CORES ?= 2
CONFIG ?= config/config.yaml
REPORT ?= results/report.html
LOCK ?= requirements.lock
BIN := $(abspath $(VENV))/bin
export PATH := $(BIN):$(PATH)
# One thread per process for BLAS and numba: parallelism comes from Dask workers.
export OMP_NUM_THREADS = 1
export OPENBLAS_NUM_THREADS = 1
export MKL_NUM_THREADS = 1
export NUMBA_NUM_THREADS = 1

.PHONY: run test smoke lint report bench paper paper-planar speed-sweep studies-tables lock clean

# The exact versions of requirements.lock, then the package itself without resolving again.
$(VENV)/.installed: pyproject.toml $(LOCK)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r $(LOCK)
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

lock:  ## refresh requirements.lock: the newest versions pyproject.toml allows, in a fresh venv
	rm -rf $(VENV)-lock
	$(PYTHON) -m venv $(VENV)-lock
	$(VENV)-lock/bin/python -m pip install --quiet --upgrade pip
	$(VENV)-lock/bin/python -m pip install --quiet -e ".[test]"
	{ echo "# Exact versions of every dependency (runtime and test), for Python 3.11 on Linux x86-64."; \
	  echo "# make installs from it; refresh with 'make lock' (newest versions pyproject.toml allows)."; \
	  $(VENV)-lock/bin/python -m pip freeze --exclude-editable; } > $(LOCK)
	rm -rf $(VENV)-lock

run: $(VENV)/.installed  ## set up, run the default workflow on $(CORES) cores, write its report
	$(BIN)/snakemake --cores $(CORES) --configfile $(CONFIG)
	$(BIN)/snakemake --cores 1 --configfile $(CONFIG) --report $(REPORT)

test: $(VENV)/.installed  ## set up and run the test suite
	$(BIN)/python -m pytest -q

paper: $(VENV)/.installed  ## the paper's study: the German spectrum's densities, then config/paper.yaml with its summary and report (hours: in parts)
	$(BIN)/snakemake --cores $(CORES) --configfile config/paper-german.yaml --until pdem
	$(BIN)/snakemake --cores $(CORES) --configfile config/paper.yaml
	$(BIN)/snakemake --cores 1 --configfile config/paper.yaml --report results/paper/report.html

paper-planar: $(VENV)/.installed  ## the paper's case on the planar model: the Chinese spectrum's densities, then config/paper-planar.yaml (German) with its summary and report (hours on 2 cores: in parts)
	$(BIN)/snakemake --cores $(CORES) --configfile config/paper-planar-chinese.yaml --until pdem
	$(BIN)/snakemake --cores $(CORES) --configfile config/paper-planar.yaml
	$(BIN)/snakemake --cores 1 --configfile config/paper-planar.yaml --report results/paper-planar/report.html

speed-sweep: $(VENV)/.installed  ## Fig. 19 by PDEM: the dynamic coefficient on the random track against speed (config/speed-sweep.yaml, 54 min on 2 cores)
	$(BIN)/snakemake --cores $(CORES) --configfile config/speed-sweep.yaml -- random_sweep

studies-tables: $(VENV)/.installed  ## the README's paper tables, from the tables committed under studies/
	$(BIN)/python studies/tables.py

smoke: $(VENV)/.installed  ## the 2-core smoke workflows of CI, planar and spatial
	$(BIN)/snakemake --cores 2 --configfile config/ci.yaml
	$(BIN)/snakemake --cores 2 --configfile config/spatial-ci.yaml

lint: $(VENV)/.installed
	$(BIN)/snakemake --lint
	$(BIN)/ruff check src tests benchmarks studies

report: $(VENV)/.installed  ## Snakemake's report of a finished run, every figure with its caption
	$(BIN)/snakemake --cores 1 --configfile $(CONFIG) --report $(REPORT)

bench: $(VENV)/.installed  ## seconds per sample and samples per second (not a test): the default, both paper cases
	$(BIN)/python benchmarks/bench_simulate.py
	$(BIN)/python benchmarks/bench_simulate.py --samples 5 --solver fast config/config.yaml config/planar.yaml config/paper-planar.yaml
	$(BIN)/python benchmarks/bench_simulate.py --samples 5 --solver exact config/config.yaml config/planar.yaml config/paper-planar.yaml
	$(BIN)/python benchmarks/bench_simulate.py --samples 3 config/config.yaml config/paper.yaml

clean:
	rm -rf results .snakemake
