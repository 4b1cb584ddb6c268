#!/bin/sh
# setup.sh: the Debian packages of the peer libraries (scripts/peers/, docs/peers.md):
# CGAL 5.5 (libcgal-dev with libeigen3-dev, and g++ for the driver), VTK 9's Python
# module (python3-vtk9), MeshLab 2020.09 (meshlab) and a virtual X server for
# meshlabserver (xvfb).  Like scripts/setup.sh: run as root, it installs what is
# missing with apt-get; otherwise it prints the exact command and exits 1.
#   sh scripts/peers/setup.sh            install (root) or print the command
#   sh scripts/peers/setup.sh --check    exit 0 when everything is installed, 1 otherwise (quiet)
#   sh scripts/peers/setup.sh --missing  print the missing packages (one line)
# HX_NO_PEERS=1 makes every package look missing (to test a machine without peers:
# the peer rows and tests are then skipped, and nothing is installed).
set -eu
pkgs="g++ libcgal-dev libeigen3-dev python3 python3-vtk9 meshlab xvfb"
missing=""
for p in $pkgs; do
    [ -z "${HX_NO_PEERS:-}" ] && dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' \
        || missing="$missing $p"
done
if [ -n "${HX_NO_PEERS:-}" ] && [ -z "${1:-}" ]; then
    echo "peers/setup.sh: HX_NO_PEERS is set: every peer counts as missing, nothing installed" >&2
    exit 1
fi
case "${1:-}" in
    --check) [ -z "$missing" ]; exit ;;
    --missing) echo "${missing# }"; exit 0 ;;
esac
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
    echo "peers/setup.sh: missing Debian packages:$missing" >&2
    echo "peers/setup.sh: run: sudo apt-get install -y$missing" >&2
    exit 1
fi
echo "peers/setup.sh: installing$missing (large: MeshLab and VTK pull in Qt and friends)" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -q $missing >/dev/null 2>&1 || {
    apt-get update -q >/dev/null
    apt-get install -y -q $missing >/dev/null
}
