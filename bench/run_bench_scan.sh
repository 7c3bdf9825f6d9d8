#!/bin/bash
# Runs the MSSScan vs Csound scantable benchmark (bench/bench_scan.py) and writes its
# Markdown report to bench/out/REPORT_scan.md. Installs Debian's csound if missing;
# uses the Debian python3 (numpy, for the artefact column) when there is one.
set -eu
. "$(dirname "$0")/bench_common.sh"
need_plugin MSSScan.so
if ! command -v csound > /dev/null; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends csound
fi
py=python3
[ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import numpy" 2> /dev/null && py=/usr/bin/python3
mkdir -p "$here/out"
"$py" "$here/bench_scan.py" "$@" --json "$here/out/scan.json" | tee "$here/out/REPORT_scan.md"
