#!/bin/bash
# Packaging test: `cmake --install` (into a staging DESTDIR) gives a complete package whose
# classes, help and plugins work alone; the release zip (make package) unpacked into an
# Extensions folder plays an example; the source folder works as a Quark.
#   run.sh BUILD_DIR INSTALL_DIR VERSION PLATFORM
set -euo pipefail
build=$1 install_dir=$2 version=$3 platform=$4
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

# the release zip, unpacked into an Extensions folder as a user would: the folder MSS with
# every plugin, class, help file and example, and an example renders with it alone
name=MSS-$version-$platform
"$repo/scripts/make-package" "$build" "$name" "$tmp/dist" > /dev/null
ext=$tmp/Extensions
mkdir -p "$ext"
(cd "$ext" && unzip -q "$tmp/dist/$name.zip")
[ "$(ls "$ext")" = MSS ] || { echo "FAIL: $name.zip does not hold the one folder MSS/ (has: $(ls "$ext"))"; exit 1; }
for so in "$build"/plugins/*.so; do
    [ -f "$ext/MSS/plugins/$(basename "$so")" ] || { echo "FAIL: $(basename "$so") is not in $name.zip"; exit 1; }
done
for f in $(cd "$repo" && git ls-files --cached --others --exclude-standard classes HelpSource examples docs); do
    [ -f "$ext/MSS/$f" ] || { echo "FAIL: $f is not in $name.zip"; exit 1; }
done
echo "ok: $name.zip holds MSS/ with every plugin, class, help file, example and docs page"
# MSSRender takes the plugins of MSS_BUILD_DIR/plugins: the unpacked package's
MSS_SCLANG_REPO_CLASSES=0 MSS_SCLANG_INCLUDE=$ext/MSS MSS_BUILD_DIR=$ext/MSS \
    python3 "$repo/tests/examples/check_example.py" "$ext/MSS/examples/demo.scd" | sed 's/^/ok: the zip plays demo.scd: /'

# the source folder as a Quark (a copy named MSS, as a clone is)
mkdir -p "$tmp/quarks/MSS"
(cd "$repo" && git ls-files -z --cached --others --exclude-standard | xargs -0 cp --parents -t "$tmp/quarks/MSS")
MSS_SCLANG_REPO_CLASSES=0 "$run" "$here/quark.scd" "$tmp/quarks/MSS" "$version" | grep -E "^(ok|FAIL|[0-9]+ failed)"
MSS_SCLANG_REPO_CLASSES=0 MSS_SCLANG_INCLUDE=$tmp/quarks/MSS "$run" "$here/installed.scd" "$tmp/quarks/MSS" "$build/plugins" | grep -E "^(ok|FAIL|[0-9]+ failed)"
