#!/bin/sh
# test_out_of_tree.sh BUILD_DIR SOURCE_DIR [LIBDIR [CMAKE]]
#
# The example plugins as a user builds them: install mavuq from BUILD_DIR
# into a fresh temporary prefix, build plugins/examples/constant_force.c
# (a disturbance) and quadratic.c (a surrogate) there with their Makefile
# and pkg-config (LIBDIR is CMake's CMAKE_INSTALL_LIBDIR, default lib),
# check that they link nothing of libmavuq, then let the installed mavuq
# load the disturbance by path and fly the open-loop quadrotor at hover
# under the constant force F: r(t) - r(0) = F/m t^2/2, which RK4
# integrates exactly. The stock lua5.4 does the same through the installed
# module (require "mavuq"). Then check_quadratic.lua fits the surrogate to
# a random F and checks it against the analytic moments. Last, the install
# is moved elsewhere and still loads a plugin by name from its own plugin
# directory.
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

echo "== build the examples with their Makefile"
mkdir "$tmp/example"
cp "$src/plugins/examples/constant_force.c" "$src/plugins/examples/quadratic.c" \
   "$src/plugins/examples/Makefile" "$tmp/example/"
PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
export PKG_CONFIG_PATH
${MAKE:-make} -C "$tmp/example"
plugin=$tmp/example/constant_force.so
surrogate=$tmp/example/quadratic.so
standalone_plugin "$plugin" "$surrogate"

echo "== fly it with the installed mavuq"
cat > "$tmp/example/check.lua" <<'EOF'
local path = assert(arg[1], "usage: check.lua PLUGIN")

-- load by path: the component's table of information
local info = uq.load_plugin(path)
assert(type(info) == "table", "uq.load_plugin: expected a table, got " .. type(info))
assert(info.kind == "disturbance" and info.name == "constant_force",
       string.format("uq.load_plugin: got kind %s, name %s", tostring(info.kind),
                     tostring(info.name)))
assert(uq.disturbance.constant_force, "no constructor uq.disturbance.constant_force")

-- uq.components() gives the file as its origin; uq.plugins() lists it with its file
local origin
for _, c in ipairs(uq.components()) do
  if c.name == "constant_force" then origin = c.origin end
end
assert(origin == path, "uq.components(): origin " .. tostring(origin) .. ", want " .. path)
local listed
for _, p in ipairs(uq.plugins()) do
  if p.name == "constant_force" then listed = p end
end
assert(listed, "uq.plugins() does not list constant_force")
assert(listed.kind == "disturbance" and listed.version == "1.0",
       "uq.plugins(): kind " .. tostring(listed.kind) .. ", version " ..
       tostring(listed.version))
assert(listed.file == path, "uq.plugins(): file " .. tostring(listed.file) .. ", want " ..
       path .. " (origin = " .. tostring(listed.origin) .. ")")

-- loading it again is refused
local ok, msg = pcall(uq.load_plugin, path)
assert(not ok, "loading the plugin twice was accepted")
assert(tostring(msg):find("already registered", 1, true), "second load: " .. tostring(msg))

-- its schema is checked like a built-in one
ok, msg = pcall(uq.disturbance.constant_force, { force = { 0, 0, 2e3 } })
assert(not ok and tostring(msg):find("force[3]", 1, true), "out of range: " .. tostring(msg))

-- open loop at hover, 10 m up, under F: r(t) - r(0) = F/m t^2/2
local F = { 0.3, -0.2, 0.1 }
local r0 = { 0, 0, 10 }
local q = uq.plant.quadrotor { position = r0 }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local run = uq.simulate {
  plant = q,
  controller = uq.controller.openloop { speed = { w, w, w, w } },
  disturbance = uq.disturbance.constant_force { force = F },
  duration = 2,
}
assert(run.status == "completed", tostring(run))
local final = run:final()
local t = final.t
assert(math.abs(t - 2) < 1e-12, "final time " .. t)
for k, c in ipairs { "rx", "ry", "rz" } do
  local want = r0[k] + F[k] / q.mass * t * t / 2
  local err = math.abs(final[c] - want)
  assert(err <= 1e-9, string.format("%s(%g) = %.15g, want F/m t^2/2 = %.15g (error %.3g)", c,
                                    t, final[c], want, err))
  print(string.format("%s(%g) - %s(0) = %.12f m, F/m t^2/2 = %.12f m, error %.1e", c, t, c,
                      final[c] - r0[k], want - r0[k], err))
end
print("plugin_example_out_of_tree: all checks passed")
EOF
"$prefix/bin/mavuq" "$tmp/example/check.lua" "$plugin"

echo "== the surrogate example, from Lua"
"$prefix/bin/mavuq" "$src/plugins/examples/check_quadratic.lua" "$plugin" "$surrogate"

echo "== the same with the stock interpreter and the installed module"
if [ "${MAVUQ_SANITIZED:-0}" = 1 ]; then
    echo "skipped: a sanitized module cannot be loaded by the stock interpreter"
else
    LUA_CPATH="$prefix/$libdir/lua/5.4/?.so" lua5.4 -e 'uq = require "mavuq"' \
        "$tmp/example/check.lua" "$plugin"
fi

echo "== an installed tree moved elsewhere finds its own plugins by name"
cp "$plugin" "$prefix/$libdir/mavuq/plugins/"
mv "$prefix" "$tmp/moved"
"$tmp/moved/bin/mavuq" -e 'local info = uq.load_plugin("constant_force")
assert(info.name == "constant_force", info.name)
assert(uq.plugins()[1].file:find("/moved/", 1, true), uq.plugins()[1].file)
print("relocated: " .. uq.plugins()[1].file)'
