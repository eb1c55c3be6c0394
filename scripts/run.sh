#!/bin/sh
# Set up, build, and run the main job: the seed's Fig. 4 and Table 2
# reproduced, tables and plots written to results/.
set -eu
cd "$(dirname "$0")/.."
sh scripts/setup.sh
cmake -S . -B build
cmake --build build -j"$(nproc)"
build/mavuq scenarios/paper_fig4.lua out=results
build/mavuq scenarios/paper_table2.lua out=results
echo "tables (CSV) and plots (SVG, PNG) are in $(pwd)/results"
