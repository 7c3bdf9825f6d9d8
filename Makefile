# MSS top-level commands (thin wrappers over CMake). Each first installs the Debian
# packages it needs, if missing (scripts/setup-debian.sh).
BUILD ?= build
JOBS ?= 2
DEMO_OUT ?= $(BUILD)/demo.wav

.PHONY: all setup build test demo install install-plugins clean

all: build

setup:
	@scripts/setup-debian.sh

build: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@scripts/render-example examples/demo.scd $(DEMO_OUT)
	@echo "demo rendered: $(abspath $(DEMO_OUT))"

install: build
	cmake --install $(BUILD)

# The plugins alone, for a Quark install of this folder (which brings classes and help).
install-plugins: build
	cmake --install $(BUILD) --component plugins

clean:
	rm -rf $(BUILD)
