#!/bin/sh
# headers_alone.sh CC INCLUDE_DIR
#
# Each public header (INCLUDE_DIR/mavuq/*.h) compiles alone, included twice
# (its include guard), as C11 with every warning an error: none leans on
# another header included before it.
set -eu
cc=$1
include=$2
count=0
status=0
for header in "$include"/mavuq/*.h; do
    [ -e "$header" ] || break
    name=mavuq/$(basename "$header")
    if ! printf '#include "%s"\n#include "%s"\n' "$name" "$name" |
         "$cc" -std=c11 -pedantic -Wall -Wextra -Werror -fsyntax-only -I "$include" -x c -; then
        echo "$name does not compile alone" >&2
        status=1
    fi
    count=$((count + 1))
done
if [ "$count" -eq 0 ]; then
    echo "no public header in $include/mavuq" >&2
    exit 1
fi
echo "$count public headers, each compiles alone"
exit $status
