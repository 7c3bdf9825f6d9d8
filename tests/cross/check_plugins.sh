#!/bin/bash
# A cross-built plugin loads the way a server loads it: it exports the entry points
# SuperCollider's PluginLoad declares (load, api_version, server_type) and, on Windows,
# imports no MinGW runtime DLL (libstdc++, libgcc, winpthread: the servers do not ship
# them) and nothing of the server (its interface table is passed to load).
#   check_plugins.sh PLUGIN_DIR
set -uo pipefail
dir=$1 failed=0 n=0
for p in "$dir"/*.so "$dir"/*.scx; do
    [ -f "$p" ] || continue
    n=$((n + 1))
    name=$(basename "$p")
    case "$p" in
    *.scx) symbols=$(x86_64-w64-mingw32-objdump -p "$p" | sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p')
        imports=$(x86_64-w64-mingw32-objdump -p "$p" | sed -n 's/^\s*DLL Name: //p')
        bad=$(grep -viE '^(kernel32|msvcrt|ucrtbase|api-ms-win-[a-z0-9-]+|user32|advapi32)\.dll$' <<< "$imports" || true)
        if [ -n "$bad" ]; then
            echo "FAIL: $name imports $(echo $bad)"
            failed=$((failed + 1))
        fi ;;
    *) symbols=$(readelf --dyn-syms -W "$p" | awk '$7 != "UND" { print $8 }') ;;
    esac
    for sym in load api_version server_type; do
        if ! grep -qw "$sym" <<< "$symbols"; then
            echo "FAIL: $name does not export $sym"
            failed=$((failed + 1))
        fi
    done
done
[ "$n" -gt 0 ] || { echo "FAIL: no plugin in $dir"; exit 1; }
[ "$failed" -eq 0 ] && echo "ok: $n plugins export load, api_version, server_type"
exit $failed
