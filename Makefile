# Set-up and the two everyday jobs, on a fresh machine with Python 3.11, cmake, a C/C++ compiler
# and no ROS:
#   make demo   builds .venv, starts the node and sends it a lock-to-lock steering sweep
#   make test   builds .venv and runs the whole test suite (on TEST_WORKERS=2 processes)
#   make bench  builds .venv, runs the benchmark (about 45 min), writes bench/records/benchmark.json
#   make soak   builds .venv, runs the node at 1 kHz for 10 min, writes bench/records/soak.json
#   make stops  builds .venv, stops the node 40 times per executor under load, writes
#               bench/records/stops.json
#   make docs   builds .venv, builds the documentation site (doc/) into build/docs with Sphinx
#   make rosdoc2  builds the same site as docs.ros.org does, with rosdoc2 in .venv-rosdoc2, into
#               build/rosdoc2/docs_output/steer_tyre_kinematics; fails on any warning
# DDS stays on this machine, on a domain of its own (override ROS_DOMAIN_ID if it is taken).

VENV ?= .venv
PYTHON ?= python3
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_DOMAIN_ID ?= 61

.PHONY: bench demo docs rosdoc2 soak stops test venv

venv: $(VENV)/.installed

$(VENV)/.installed: requirements.txt setup.py interfaces/build.sh
	$(PYTHON) -m venv $(VENV)
	touch $(VENV)/COLCON_IGNORE  # its ROS wheels ship package.xml files colcon would crawl
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r requirements.txt
	# tf2_msgs and ackermann_msgs, which the registry lacks, built into the venv unless they
	# import already (from a ROS installation); needs cmake and a C/C++ compiler.
	interfaces/build.sh $(VENV)
	# setup.cfg installs the executables into lib/<package>, where ros2 run looks; here they go
	# into .venv/bin, on the PATH of the venv.
	printf '[develop]\nscript_dir=$$base/bin\n[install]\ninstall_scripts=$$base/bin\n' \
		> $(VENV)/scripts_in_bin.cfg
	DIST_EXTRA_CONFIG=$(VENV)/scripts_in_bin.cfg \
		$(VENV)/bin/pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

demo: venv
	$(VENV)/bin/steer_tyre_demo

docs: venv
	$(VENV)/bin/python -m sphinx -W --keep-going -b html doc build/docs

# rosdoc2 in a venv of its own, not among the project's requirements: rosdoc2 and the packages of
# its own pinned here; Sphinx, MyST and what autodoc imports for doc/api.md at the versions of
# requirements.txt (as constraints, which take no extras).
ROSDOC2_VENV ?= .venv-rosdoc2
ROSDOC2_PACKAGES = rosdoc2==0.2.1 breathe==5.1.0 exhale==0.3.7 osrf-pycommon==2.0.2 \
	sphinx-rtd-theme==3.1.1 sphinxcontrib-jquery==4.1
AUTODOC_PACKAGES = numpy PyYAML rosbags tqdm lz4 zstandard
ROSDOC2_BUILD = build/rosdoc2

$(ROSDOC2_VENV)/.installed: requirements.txt
	$(PYTHON) -m venv $(ROSDOC2_VENV)
	grep -v '\[' requirements.txt > $(ROSDOC2_VENV)/constraints.txt
	$(ROSDOC2_VENV)/bin/pip install --quiet --disable-pip-version-check \
		-c $(ROSDOC2_VENV)/constraints.txt $(ROSDOC2_PACKAGES) $(AUTODOC_PACKAGES)
	touch $@

# rosdoc2 runs sphinx-apidoc from the PATH; it does not stop on a warning, so the log is checked.
rosdoc2: $(ROSDOC2_VENV)/.installed
	rm -rf $(ROSDOC2_BUILD) && mkdir -p $(ROSDOC2_BUILD)
	PATH=$(abspath $(ROSDOC2_VENV))/bin:$$PATH rosdoc2 build --package-path . \
		-d $(ROSDOC2_BUILD)/docs_build -o $(ROSDOC2_BUILD)/docs_output \
		-c $(ROSDOC2_BUILD)/cross_reference > $(ROSDOC2_BUILD)/log 2>&1 \
		|| { cat $(ROSDOC2_BUILD)/log; exit 1; }
	@if grep -E 'WARNING|ERROR|CRITICAL' $(ROSDOC2_BUILD)/log; then \
		echo 'rosdoc2: the warnings above (all in $(ROSDOC2_BUILD)/log)'; exit 1; fi
	@echo 'rosdoc2: no warning; $(ROSDOC2_BUILD)/docs_output/steer_tyre_kinematics/index.html'

# The suite runs on TEST_WORKERS processes (pytest-xdist), each test file on one of them so that
# a file's fixtures are set up once; each process claims a ROS domain of its own (conftest.py).
TEST_WORKERS ?= 2

test: venv
	$(VENV)/bin/python -m pytest -n $(TEST_WORKERS) --dist loadfile test

bench: venv
	$(VENV)/bin/python bench/run.py --output bench/records/benchmark.json

soak: venv
	$(VENV)/bin/python bench/soak.py --rate 1000 --duration 600 --output bench/records/soak.json

stops: venv
	$(VENV)/bin/python bench/stops.py --stops 40 --output bench/records/stops.json
