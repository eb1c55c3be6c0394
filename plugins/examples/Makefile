# Build the example plugins against an installed mavuq, found by pkg-config:
#
#   make                                          # pkg-config finds mavuq
#   PKG_CONFIG_PATH=<prefix>/lib/pkgconfig make   # mavuq under <prefix>
#
# then: mavuq -e 'uq.load_plugin("./constant_force.so")'
#       mavuq -e 'uq.load_plugin("./quadratic.so")'

PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -Wall -Wextra
# -z defs: every symbol must resolve at link time, which shows that the
# plugin needs nothing of libmavuq (its services come through env->host)
LDFLAGS ?= -Wl,-z,defs

MAVUQ_CFLAGS = $(shell $(PKG_CONFIG) --cflags mavuq-plugin 2>/dev/null)
MAVUQ_LIBS = $(shell $(PKG_CONFIG) --libs mavuq-plugin 2>/dev/null)

all: constant_force.so quadratic.so

%.so: %.c
	@$(PKG_CONFIG) --print-errors --exists mavuq-plugin || { echo "set PKG_CONFIG_PATH" \
	  "to the pkgconfig directory of the mavuq install, e.g. <prefix>/lib/pkgconfig" >&2; \
	  exit 1; }
	$(CC) $(CFLAGS) -shared -fPIC $(MAVUQ_CFLAGS) $< -o $@ $(LDFLAGS) $(MAVUQ_LIBS) -lm

clean:
	rm -f constant_force.so quadratic.so

.PHONY: all clean
