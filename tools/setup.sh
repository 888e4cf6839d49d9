#!/bin/sh
# Installs the Debian 12 packages flotsam needs, only those that are missing (run as root).
set -eu
PACKAGES="cmake g++ make libeigen3-dev libsuitesparse-dev libhdf5-dev catch2 libyaml-cpp-dev
libcli11-dev libfmt-dev libbullet-dev python3-h5py python3-matplotlib python3-numpy python3-yaml"
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "setup: installing$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends $missing
fi
