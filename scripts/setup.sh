#!/bin/sh
# setup.sh: make sure the Debian packages the harness needs are installed.
# Run as root, it installs what is missing with apt-get; otherwise it stops
# with the exact command to run.  Called by the Makefile before the first build.
# python3 runs the peer drivers' scripts and the peers' tests in "make test" (their
# fake-driver cases run even when no peer library is installed).
set -eu
pkgs="libgsl-dev libqhull-dev gnuplot-nox pkg-config make gcc python3"
missing=""
for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' \
        || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing Debian packages:$missing" >&2
    echo "setup.sh: run: sudo apt-get install -y$missing" >&2
    exit 1
fi
echo "setup.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -q --no-install-recommends $missing >/dev/null 2>&1 || {
    apt-get update -q >/dev/null
    apt-get install -y -q --no-install-recommends $missing >/dev/null
}
