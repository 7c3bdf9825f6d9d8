#!/bin/sh
# Runs a Windows test program under wine (CMAKE_CROSSCOMPILING_EMULATOR of the MinGW
# toolchain): a prefix of its own (made on first use, without the Mono and Gecko
# installers' dialogs), no wine debug chatter on stderr.
: "${WINEPREFIX:=${XDG_CACHE_HOME:-$HOME/.cache}/mss-wine}"
export WINEPREFIX
export WINEDEBUG="${WINEDEBUG:--all}"
export WINEDLLOVERRIDES="${WINEDLLOVERRIDES:-mscoree,mshtml=}"
exec wine "$@"
