# my_robot through pkg-config, without CMake:
#   PKG_CONFIG_PATH=<rprime prefix>/lib/pkgconfig make [BUILD=dir]
PKG_CONFIG ?= pkg-config
CXX ?= c++
CXXFLAGS ?= -O2 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast
BUILD ?= build-make
SRC := src/main.cpp src/rover.cpp src/rover_hal.cpp src/panic.cpp
HDR := $(wildcard include/my_robot/*.hpp)

RPRIME_CFLAGS := $(shell $(PKG_CONFIG) --cflags rprime)
RPRIME_LIBS := $(shell $(PKG_CONFIG) --libs rprime)
ifeq ($(strip $(RPRIME_LIBS)),)
$(error pkg-config cannot find rprime: set PKG_CONFIG_PATH to <prefix>/lib/pkgconfig)
endif

$(BUILD)/my_robot: $(SRC) $(HDR)
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) $(RPRIME_CFLAGS) -Iinclude -o $@ $(SRC) $(RPRIME_LIBS)

clean:
	rm -rf $(BUILD)

.PHONY: clean
