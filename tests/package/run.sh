#!/bin/bash
# Packaging test: `cmake --install` (into a staging DESTDIR) gives a complete package whose
# classes, help and plugins work alone; the source folder works as a Quark.
#   run.sh BUILD_DIR INSTALL_DIR VERSION
set -euo pipefail
build=$1 install_dir=$2 version=$3
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
run=$repo/scripts/sclang-run
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

newest=$(sed -n 's/^## \[\([0-9][0-9.]*\)\].*/\1/p' "$repo/CHANGELOG.md" | head -1)
[ "$newest" = "$version" ] || { echo "FAIL: CHANGELOG's newest version '$newest' is not the build's $version"; exit 1; }

# make install's layout, staged
DESTDIR=$tmp/stage cmake --install "$build" > "$tmp/install.log"
pkg=$tmp/stage$install_dir
for so in "$build"/plugins/*.so; do
    [ -f "$pkg/plugins/$(basename "$so")" ] || { echo "FAIL: $(basename "$so") is not installed"; exit 1; }
done
for f in $(cd "$repo" && git ls-files --cached --others --exclude-standard classes HelpSource examples docs); do
    [ -f "$pkg/$f" ] || { echo "FAIL: $f is not installed"; exit 1; }
done
echo "ok: the install has every plugin, class, help file, example and docs page"
MSS_SCLANG_REPO_CLASSES=0 MSS_SCLANG_INCLUDE=$pkg "$run" "$here/installed.scd" "$pkg" "$pkg/plugins" | grep -E "^(ok|FAIL|[0-9]+ failed)"

# the source folder as a Quark (a copy named MSS, as a clone is)
mkdir -p "$tmp/quarks/MSS"
(cd "$repo" && git ls-files -z --cached --others --exclude-standard | xargs -0 cp --parents -t "$tmp/quarks/MSS")
MSS_SCLANG_REPO_CLASSES=0 "$run" "$here/quark.scd" "$tmp/quarks/MSS" "$version" | grep -E "^(ok|FAIL|[0-9]+ failed)"
MSS_SCLANG_REPO_CLASSES=0 MSS_SCLANG_INCLUDE=$tmp/quarks/MSS "$run" "$here/installed.scd" "$tmp/quarks/MSS" "$build/plugins" | grep -E "^(ok|FAIL|[0-9]+ failed)"
