# The two commands of the README: `make run` and `make test`. Both build .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
SCENARIO ?= water_tank

.PHONY: run test lint replicate images clean viewer-deps bytecode

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	@touch $(STAMP)

# The project's own modules byte-compiled (only the changed ones): this machine kind sets
# PYTHONDONTWRITEBYTECODE=1, so without it every process compiled ~150 modules, ~80 ms of each `bench run`.
bytecode: $(STAMP)
	@$(BIN)/python -m compileall -q -j 0 bench robots planner drivers scenarios tests benchmarks >/dev/null

# Debian packages the headless rerun viewer needs (software Vulkan); installed once, as root.
VIEWER_DEBS := mesa-vulkan-drivers libvulkan1
viewer-deps:
	@dpkg -s $(VIEWER_DEBS) >/dev/null 2>&1 || { apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(VIEWER_DEBS) >/dev/null; }

run: $(STAMP) bytecode viewer-deps
	$(BIN)/bench run $(SCENARIO)
	$(BIN)/bench view runs/$(SCENARIO)/latest

# Real SocketCAN for the `vcan` tests (tests/vcan/README.md): without a native vcan0, the suite
# boots a small qemu guest (Debian kernel + busybox initramfs, cached in .cache/vcan-guest/).
VCAN_GUEST := tests/vcan/guest.py
.PHONY: vcan-guest vcan-test

vcan-guest:
	$(PYTHON) $(VCAN_GUEST) fetch

vcan-test: $(STAMP) vcan-guest
	$(BIN)/python -m pytest -q tests/vcan

# The two-process CAN runs (plant in `bench drives --scenario`, master in `bench run --drives remote`) over the
# guest's real vcan0, for a machine whose kernel has no CAN; the run folders stay in the printed results folder.
.PHONY: vcan-demo
vcan-demo: $(STAMP) vcan-guest
	$(BIN)/python $(VCAN_GUEST) run tests/vcan/test_remote_plant.py

test: $(STAMP) bytecode viewer-deps vcan-guest
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q --durations=15

replicate: $(STAMP)
	$(BIN)/bench replicate

# The README's pictures, regenerated from fresh runs through the headless viewer.
images: $(STAMP) viewer-deps
	$(BIN)/python -m bench.review.readme_images

lint: $(STAMP)
	$(BIN)/ruff check .

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache
