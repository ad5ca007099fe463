#!/bin/sh
# Install the Debian packages the build, the tests and the demo need.
# As root: installs what is missing with apt-get. Otherwise: prints the
# exact command and fails, so nothing half-builds.
set -e
# extra packages may be named on the command line (make fuzz: clang)
PKGS=${*:-"liblcm-dev liblcm-bin libfftw3-dev libopencv-dev libcmocka-dev g++ pkg-config iproute2 help2man"}
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ]; then
    echo "deps: installing$missing" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
else
    echo "deps: missing Debian packages:$missing" >&2
    echo "deps: run: sudo apt-get update && sudo apt-get install -y --no-install-recommends$missing" >&2
    exit 1
fi
