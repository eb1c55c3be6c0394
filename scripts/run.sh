#!/bin/sh
# Set up, build, and run the main scenario.
set -eu
cd "$(dirname "$0")/.."
sh scripts/setup.sh
cmake -S . -B build
cmake --build build -j"$(nproc)"
build/mavuq scenarios/seed_mission.lua
build/mavuq scenarios/table2_nominal.lua
