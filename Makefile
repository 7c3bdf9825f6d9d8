# MSS top-level commands (thin wrappers over CMake). Each first installs the Debian
# packages it needs, if missing (scripts/setup-debian.sh).
BUILD ?= build
JOBS ?= 2
DEMO_OUT ?= $(BUILD)/demo.wav
# cross-builds (cmake/toolchains/): aarch64 Linux, tested under qemu; Windows, under wine
ARM_BUILD ?= build-arm
WIN_BUILD ?= build-win
configure = cmake -S . -B $(1) -DCMAKE_BUILD_TYPE=Release $(2)
configure_arm = $(call configure,$(ARM_BUILD),-DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake)
configure_win = $(call configure,$(WIN_BUILD),-DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/x86_64-w64-mingw32.cmake)

.PHONY: all setup build test demo install install-plugins cross-build cross-test package clean

all: build

setup:
	@scripts/setup-debian.sh

build: setup
	$(call configure,$(BUILD))
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The plugins only (the tests take minutes more to build: make test builds them).
demo: setup
	$(call configure,$(BUILD))
	cmake --build $(BUILD) --target mss_scsynth_plugins -j$(JOBS)
	@MSS_BUILD_DIR=$(abspath $(BUILD)) scripts/render-example examples/demo.scd $(DEMO_OUT)
	@echo "demo rendered: $(abspath $(DEMO_OUT))"

install: build
	cmake --install $(BUILD)

# The plugins alone, for a Quark install of this folder (which brings classes and help).
install-plugins: build
	cmake --install $(BUILD) --component plugins

# Every plugin and the engine tests for both targets; the engine tests run on them.
cross-build: setup
	$(configure_arm)
	cmake --build $(ARM_BUILD) -j$(JOBS)
	$(configure_win)
	cmake --build $(WIN_BUILD) -j$(JOBS)

cross-test: cross-build
	cd $(ARM_BUILD) && ctest -L 'engine|plugins' --output-on-failure -j$(JOBS)
	cd $(WIN_BUILD) && ctest -L 'engine|plugins' --output-on-failure -j$(JOBS)

# dist/MSS-<version>-<platform>.zip for linux-x86_64, linux-aarch64, windows-x86_64
# (the plugins only are built: no test).
package: setup
	$(call configure,$(BUILD))
	cmake --build $(BUILD) --target mss_package -j$(JOBS)
	$(configure_arm)
	cmake --build $(ARM_BUILD) --target mss_package -j$(JOBS)
	$(configure_win)
	cmake --build $(WIN_BUILD) --target mss_package -j$(JOBS)

clean:
	rm -rf $(BUILD) $(ARM_BUILD) $(WIN_BUILD)
