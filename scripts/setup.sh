#!/bin/sh
# Install the Debian packages that building and testing mavuq needs, when any
# is missing (apt-get update first). Runs as root, or through sudo.
set -eu
packages="cmake make gcc pkg-config liblua5.4-dev lua5.4 libreadline-dev liblapacke-dev
libblas-dev libopenblas-dev groff-base tmux gnuplot-nox libhdf5-dev hdf5-tools
libopenmpi-dev openmpi-bin python3-openturns zlib1g-dev python3-h5py"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing="$missing $p"
done
[ -z "$missing" ] && exit 0
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
echo "mavuq setup: installing$missing"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends $missing
