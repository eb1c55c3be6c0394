#!/bin/sh
# test_install.sh BUILD_DIR SOURCE_DIR LIBDIR DOCDIR CMAKE GENERATOR CC NAME...
#
# libmavuq as a C program's library: install mavuq from BUILD_DIR into a
# fresh temporary prefix (LIBDIR and DOCDIR are CMake's
# CMAKE_INSTALL_LIBDIR and CMAKE_INSTALL_DOCDIR), check that the example
# plugins are installed under DOCDIR/examples as plugins/examples holds
# them, then build tests/install/app.c out of the source tree twice, as
# the README says a user does: by the README's `cc app.c` command (with CC
# and pkg-config's flags of mavuq), and with CMake through
# find_package(mavuq) (GENERATOR, CMAKE_PREFIX_PATH the prefix), by
# tests/install/CMakeLists.txt, which holds the README's lines of CMake.
# Each binary must use the installed libmavuq and pass app.c's checks
# (the registry holds the built-in components NAME... and no other;
# closed-form moments and Sobol indices of a function of two random inputs
# by PCE and Monte Carlo).
# PKG_CONFIG names pkg-config; APP_CFLAGS are added to the app's compile
# and link (the sanitizers' flags in a sanitized build, whose libmavuq
# needs their runtime loaded first).
set -eu

if [ $# -lt 7 ]; then
    echo "usage: $0 BUILD_DIR SOURCE_DIR LIBDIR DOCDIR CMAKE GENERATOR CC NAME..." >&2
    exit 2
fi
build=$1 src=$2 libdir=$3 docdir=$4 cmake=$5 generator=$6 cc=$7
shift 7
pkg_config=${PKG_CONFIG:-pkg-config}
app_cflags=${APP_CFLAGS:-}

. "$src/tests/install/temp_install.sh"
install_mavuq "$build" "$cmake" "$libdir/pkgconfig/mavuq.pc" \
    "$libdir/cmake/mavuq/mavuqConfig.cmake" "$libdir/cmake/mavuq/mavuqConfigVersion.cmake" \
    include/mavuq/uq.h "$docdir/examples"
# the example plugins as the source tree has them, but their test script
(cd "$src/plugins/examples" && ls | grep -v '^test_out_of_tree\.sh$') > "$tmp/examples.want"
(cd "$prefix/$docdir/examples" && ls) > "$tmp/examples.got"
if ! cmp -s "$tmp/examples.want" "$tmp/examples.got"; then
    echo "$prefix/$docdir/examples holds other files than plugins/examples:" >&2
    diff "$tmp/examples.want" "$tmp/examples.got" >&2 || true
    exit 1
fi
while read -r f; do
    cmp "$src/plugins/examples/$f" "$prefix/$docdir/examples/$f"
done < "$tmp/examples.want"

# The binary uses the libmavuq of the prefix, and passes its checks.
run_app() {
    app=$1
    shift
    if ! ldd "$app" | grep -q "libmavuq\.so.* => $prefix/$libdir/"; then
        ldd "$app" >&2
        echo "$app does not load $prefix/$libdir/libmavuq.so" >&2
        exit 1
    fi
    "$app" "$@"
}

echo "== build with pkg-config"
PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
export PKG_CONFIG_PATH
mkdir "$tmp/pc"
cp "$src/tests/install/app.c" "$tmp/pc/"
# the command the README shows (its lines from "cc app.c" to one without
# a final backslash), run with CC, PKG_CONFIG, warnings as errors and libm
command=$(sed -n '/^cc app\.c /,/[^\\]$/p' "$src/README.md")
[ -n "$command" ] || { echo "README.md shows no command 'cc app.c ...'" >&2; exit 1; }
echo "$command"
command=$(printf '%s\n' "$command" | sed 's/^cc /"$cc" $app_cflags -std=c11 -Wall -Wextra -Werror /;
    s/\$(pkg-config /$("$pkg_config" /g')
(cd "$tmp/pc" && eval "$command -lm")
run_app "$tmp/pc/app" "$@"

echo "== build with find_package(mavuq)"
# the README's lines of CMake are those of tests/install/CMakeLists.txt
sed -n '/^```cmake$/,/^```$/p' "$src/README.md" | sed '1d;$d' > "$tmp/readme.cmake"
[ -s "$tmp/readme.cmake" ] || { echo "README.md shows no CMake example" >&2; exit 1; }
while read -r line; do
    grep -qxF "$line" "$src/tests/install/CMakeLists.txt" || {
        echo "README.md's CMake line is not in tests/install/CMakeLists.txt: $line" >&2
        exit 1
    }
done < "$tmp/readme.cmake"
"$cmake" -G "$generator" -S "$src/tests/install" -B "$tmp/cmake" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_FLAGS="$app_cflags -Wall -Wextra -Werror" \
    > "$tmp/configure.log" 2>&1 || {
    cat "$tmp/configure.log" >&2
    echo "configuring the app with find_package(mavuq) failed" >&2
    exit 1
}
"$cmake" --build "$tmp/cmake"
run_app "$tmp/cmake/app" "$@"
echo "test_install: both builds passed"
