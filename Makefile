# Two commands on a fresh machine: `make run` (the main job on the default scene) and `make test`.
# Each creates its own virtual environment (.venv) from the pinned constraints.txt on first use.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV ?= .venv
SCENE ?= config/wave_flume_deck_2d.yaml
OUT ?= runs/default
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_LOG_DIR ?= $(CURDIR)/runs/ros_log

.PHONY: run headless test stability validate bench install clean

$(VENV)/.installed: setup.py constraints.txt
	@$(PYTHON) -c 'import ensurepip, venv' 2>/dev/null || { echo "installing python3-venv"; \
		apt-get update -qq && apt-get install -y -qq python3-venv; }
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -c constraints.txt -e '.[test]'
	touch $@

install: $(VENV)/.installed

# The ROS 2 solver node on the default scene: publishes every topic, exits at the scene's t_end,
# leaves $(OUT)/log (rosbag2 + MCAP), recording.rrd, measurements.csv, summary.json.
run: $(VENV)/.installed
	rm -rf $(OUT)
	$(VENV)/bin/sph-ros solver --scene $(SCENE) --out $(OUT)

# The same pipeline with no ROS graph.
headless: $(VENV)/.installed
	$(VENV)/bin/sph-ros run $(SCENE) --out $(OUT)

validate: $(VENV)/.installed
	$(VENV)/bin/sph-ros --threads 1 validate --quick --out runs/validation_quick

bench: $(VENV)/.installed
	$(VENV)/bin/sph-ros bench --out runs/bench

stability: $(VENV)/.installed
	$(VENV)/bin/sph-ros stability --quick --doc docs/stability.md

test: $(VENV)/.installed
	$(VENV)/bin/python -m pytest -q

clean:
	rm -rf $(VENV) runs
