# Build the example plugin against an installed mavuq, found by pkg-config:
#
#   make                                   # mavuq installed where pkg-config looks
#   PKG_CONFIG_PATH=/opt/mavuq/lib/pkgconfig make   # or under another prefix
#
# then: mavuq -e 'uq.load_plugin("./constant_force.so")'

PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -Wall -Wextra

MAVUQ_CFLAGS = $(shell $(PKG_CONFIG) --cflags mavuq-plugin)
MAVUQ_LIBS = $(shell $(PKG_CONFIG) --libs mavuq-plugin)

all: constant_force.so

constant_force.so: constant_force.c
	@$(PKG_CONFIG) --exists mavuq-plugin || { echo "pkg-config cannot find mavuq-plugin;" \
	  "set PKG_CONFIG_PATH to <prefix>/lib/pkgconfig of the mavuq install" >&2; exit 1; }
	$(CC) $(CFLAGS) -shared -fPIC $(MAVUQ_CFLAGS) constant_force.c -o $@ $(LDFLAGS) $(MAVUQ_LIBS)

clean:
	rm -f constant_force.so

.PHONY: all clean
