# zmp's controller from C: the Cortex-M4F firmware for QEMU's mps2-an386 and the host C test.
#
#   make             the firmware ELF (builds libzmp_ffi.a for thumbv7em-none-eabihf first)
#   make run         runs it under QEMU (-icount shift=3): PASS/FAIL and instructions per tick
#   make size        flash and RAM of the firmware (arm-none-eabi-size), and of zmp-ffi's part
#   make host-test   the same checks on the host: cc, linked with the host libzmp_ffi.a
#
# Needs Debian's gcc-arm-none-eabi (no newlib: the firmware is freestanding, semihosting by
# bkpt 0xAB), qemu-system-arm, and Rust with the thumbv7em-none-eabihf target.

ROOT := ../..
CARGO ?= cargo
CARGO_TARGET_DIR ?= $(abspath $(ROOT)/target)
BUILD := $(CARGO_TARGET_DIR)/firmware-c
CARGO_FFI := $(CARGO) build --quiet --manifest-path $(ROOT)/Cargo.toml -p zmp-ffi
ARM_LIB := $(CARGO_TARGET_DIR)/thumbv7em-none-eabihf/firmware/libzmp_ffi.a
HOST_LIB := $(CARGO_TARGET_DIR)/debug/libzmp_ffi.a

ARM_CC := arm-none-eabi-gcc
ARCH := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
WARN := -std=c11 -Wall -Wextra -Werror -Wdouble-promotion
ARM_CFLAGS := $(ARCH) $(WARN) -O2 -g -ffreestanding -ffunction-sections -fdata-sections -I$(ROOT)/include
ARM_LDFLAGS := $(ARCH) -nostdlib -T link.ld -Wl,--gc-sections -Wl,-z,noexecstack -Wl,-Map=$(BUILD)/firmware.map
SOURCES := main.c check.c startup.c semihost.c
HEADERS := check.h semihost.h vectors.h $(ROOT)/include/zmp.h
QEMU := timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 \
	-semihosting-config enable=on,target=native -nographic -icount shift=3 -kernel

.PHONY: all run size host-test clean FORCE

all: $(BUILD)/firmware.elf

$(ARM_LIB): FORCE
	$(CARGO_FFI) --profile firmware --target thumbv7em-none-eabihf

$(BUILD)/firmware.elf: $(SOURCES) $(HEADERS) link.ld $(ARM_LIB)
	@mkdir -p $(BUILD)
	$(ARM_CC) $(ARM_CFLAGS) $(ARM_LDFLAGS) $(SOURCES) $(ARM_LIB) -lgcc -o $@
	@# No panic path may be linked: the tick never panics (zmp-ffi's crate documentation).
	@if arm-none-eabi-nm $@ | grep -i panic; then echo "FAIL: panic code linked into $@"; exit 1; fi

run: $(BUILD)/firmware.elf
	$(QEMU) $<

size: $(BUILD)/firmware.elf
	@arm-none-eabi-size $<
	@awk -f size.awk $(BUILD)/firmware.map
	@echo "the vectors (flash) and the three static controllers (RAM) of the test program:"
	@arm-none-eabi-nm -S $< | while read -r addr size kind name; do case "$$name" in \
	    zmp_vec_*|ctl*|moved*|never*) printf '  %-16s %6d B\n' "$$name" "0x$$size";; esac; done

$(HOST_LIB): FORCE
	$(CARGO_FFI)

$(BUILD)/host_test: host_test.c check.c check.h vectors.h $(ROOT)/include/zmp.h $(HOST_LIB)
	@mkdir -p $(BUILD)
	$(CC) $(WARN) -pedantic -O2 -I$(ROOT)/include host_test.c check.c $(HOST_LIB) \
	    -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc -o $@

host-test: $(BUILD)/host_test
	@# The header is also C++ (its extern "C" guards), where a C++ compiler is installed.
	@if command -v $(CXX) >/dev/null 2>&1; then \
	    echo '#include "zmp.h"' | $(CXX) -std=c++11 -Wall -Wextra -Werror -pedantic -I$(ROOT)/include -fsyntax-only -x c++ - \
	    && echo "include/zmp.h compiles as C++ ($(CXX))"; fi
	$<

clean:
	rm -rf $(BUILD)

FORCE:
