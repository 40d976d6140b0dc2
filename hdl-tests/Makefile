# The RTL unit against the core without Python:
#
#   make -C hdl-tests sim            # export a vector set, run every bench of it under iverilog
#   make -C hdl-tests sim-verilator  # the same set under Verilator (compiled, 2-state)
#   make -C hdl-tests vectors        # export the set again
#   make -C hdl-tests sim SET=DIR    # a set `footprint vectors` wrote to DIR, as it is
#   make -C hdl-tests sim SET_ARGS='--random 200 --seed 7 --effects aperture --format fx16'
#
# `footprint vectors` (built here with cargo) writes, beside each stage's and the unit's .hex
# file, its field header fields_<file>.vh and bench tb_<file>.v, and the set's top
# tb_vectors.v, which runs every bench with the set's parameters and fails unless every
# vector passes (hdl-tests/INTERFACE.md). The set is exported again when the binary or
# SET_ARGS change, not otherwise (so a file edited by hand is simulated as it is).
# hdl-tests/run is the full check: several sets, lint, a corrupted vector, yosys.

HDL := $(CURDIR)
ROOT := $(abspath $(HDL)/..)
TARGET := $(or $(CARGO_TARGET_DIR),$(ROOT)/target)
FOOTPRINT := $(TARGET)/debug/footprint
BUILD := $(TARGET)/hdl-make
# iverilog takes about 0.3 s per vector of the whole unit: a small set by default.
SET_ARGS ?= --random 32 --seed 2026 --hard
RTL := $(wildcard $(HDL)/rtl/*.v)
IVERILOG := iverilog -g2005 -Wall -Wno-timescale
VERILATOR := verilator --binary -j $(shell nproc) -Wno-fatal -Wno-lint -Wno-style

.PHONY: sim sim-verilator vectors clean FORCE

ifdef SET
# A set of one's own: simulated as it is, never exported over.
vectors:
	@echo "SET=$(SET) is a set of one's own: not exported over"; exit 1
else
SET := $(BUILD)/vectors
vectors: FORCE
	rm -f $(SET)/manifest.json
	$(MAKE) --no-print-directory $(SET)/manifest.json

$(SET)/manifest.json: $(FOOTPRINT) $(BUILD)/set-args
	rm -rf $(SET)
	$(FOOTPRINT) vectors $(SET_ARGS) --out $(SET)

# Rewritten only when SET_ARGS change.
$(BUILD)/set-args: FORCE
	@mkdir -p $(BUILD)
	@echo '$(SET_ARGS)' | cmp -s - $@ || echo '$(SET_ARGS)' > $@

# cargo decides whether the binary is stale (it keeps its time stamp when it is not).
$(FOOTPRINT): FORCE
	cd $(ROOT) && cargo build -q --locked --profile test -p footprint-sim --bin footprint
endif

INCLUDES := -I$(HDL)/rtl -I$(HDL)/tb -I$(SET)

sim: $(SET)/manifest.json
	@mkdir -p $(BUILD)
	$(IVERILOG) $(INCLUDES) -s tb_vectors -o $(BUILD)/tb_vectors.vvp $(SET)/tb_*.v $(RTL)
	cd $(SET) && vvp -n $(BUILD)/tb_vectors.vvp

sim-verilator: $(SET)/manifest.json
	$(VERILATOR) $(INCLUDES) --top-module tb_vectors --Mdir $(BUILD)/verilator -o tb_vectors $(SET)/tb_*.v $(RTL)
	cd $(SET) && $(BUILD)/verilator/tb_vectors

clean:
	rm -rf $(BUILD)

FORCE:
