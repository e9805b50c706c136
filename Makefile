# shaderworks: `make demo` and `make test` do all set-up on a fresh machine.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test lint format system venv clean

# Mesa's EGL and llvmpipe are the only system parts; install them when missing.
system:
	@bash scripts/ensure-system.sh

$(STAMP): pyproject.toml | system
	@test -x $(PY) || python3 -m venv $(VENV)
	@$(PY) -m pip install -q --upgrade pip >/dev/null
	@$(PY) -m pip install -q -e '.[dev,reference,cpu]'
	@touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	@$(VENV)/bin/shaderworks demo -o out

test: $(STAMP)
	@$(VENV)/bin/ruff check src tests benchmarks
	@$(VENV)/bin/ruff format --check src tests benchmarks
	@$(VENV)/bin/mypy
	@$(VENV)/bin/mypy --python-version 3.11  # numpy's stubs type far more on 3.11+
	@$(PY) -m pytest -q $(PYTEST_ARGS)

format: $(STAMP)
	@$(VENV)/bin/ruff format src tests benchmarks
	@$(VENV)/bin/ruff check --fix src tests benchmarks

clean:
	rm -rf $(VENV) out build src/*.egg-info
