#!/bin/sh
# kriging_out_of_tree.sh BUILD_DIR SOURCE_DIR [LIBDIR [CMAKE]]
#
# A third party adds a surrogate method: install mavuq from BUILD_DIR into
# a fresh temporary prefix, build the kriging plugin's sources
# (plugins/surrogates/kriging.c and its other kriging_*.c and kriging*.h
# files) there as one shared object through `pkg-config mavuq-plugin` alone, under the name
# kriging_copy (the built-in one is kriging), check that it links nothing
# of libmavuq, then load it with uq.load_plugin into the installed mavuq
# and fit it: its values and validation errors equal the built-in
# method's on the same runs, bit for bit.
set -eu

if [ $# -lt 2 ]; then
    echo "usage: $0 BUILD_DIR SOURCE_DIR [LIBDIR [CMAKE]]" >&2
    exit 2
fi
build=$1
src=$2
libdir=${3:-lib}
cmake=${4:-cmake}

. "$src/tests/install/temp_install.sh"
install_mavuq "$build" "$cmake" bin/mavuq "$libdir/pkgconfig/mavuq-plugin.pc" \
    include/mavuq/plugin.h

echo "== build kriging_copy.so through pkg-config"
mkdir "$tmp/kriging"
cp "$src"/plugins/surrogates/kriging.c "$src"/plugins/surrogates/kriging_*.c \
   "$src"/plugins/surrogates/kriging*.h "$tmp/kriging/"
PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
export PKG_CONFIG_PATH
so=$tmp/kriging/kriging_copy.so
# shellcheck disable=SC2046
${CC:-cc} -O2 -Wall -Wextra -Werror -shared -fPIC $(${PKG_CONFIG:-pkg-config} --cflags mavuq-plugin) \
    -DKRIGING_NAME='"kriging_copy"' "$tmp"/kriging/kriging*.c \
    -o "$so" -Wl,-z,defs $(${PKG_CONFIG:-pkg-config} --libs mavuq-plugin) -lm
standalone_plugin "$so"

echo "== load and fit it"
cat > "$tmp/kriging/check.lua" <<'LUA'
local info = uq.load_plugin(assert(arg[1]))
assert(info.kind == "surrogate" and info.name == "kriging_copy", tostring(info.name))
local f = function(a, b) return math.sin(3 * a) + b * b end
local inputs = { uq.uniform(-1, 1, "a"), uq.normal(0, 1, "b") }
local runs = { samples = 30, seed = 3 }
local copy = uq.pce(f, inputs, { method = "kriging_copy", kernel = "matern52", samples = 30, seed = 3 })
local built = uq.pce(f, inputs, { method = "kriging", kernel = "matern52", samples = 30, seed = 3 })
local x = { { 0.2, -0.5 }, { -0.7, 1.1 } }
local a, av = copy:eval(x, { variance = true })
local b, bv = built:eval(x, { variance = true })
for i = 1, 2 do
  assert(a[i].y == b[i].y and av[i].y == bv[i].y,
         string.format("point %d: %.17g %.17g, variances %.17g %.17g", i, a[i].y, b[i].y,
                       av[i].y, bv[i].y))
end
assert(copy:loo("y") == built:loo("y") and copy:loo("y") < 0.05, "LOO " .. copy:loo("y"))
print(string.format("kriging_copy: the built-in method's values and LOO %.3g", copy:loo("y")))
LUA
"$prefix/bin/mavuq" "$tmp/kriging/check.lua" "$so"
