#!/usr/bin/env bash
# Make sure a headless-capable Chromium is on PATH for the end-to-end book tests
# (tests/test_e2e_book.py). Installs Debian/Ubuntu's `chromium` package when the `chromium`
# command is missing; does nothing when it is present. Prints one line saying what it did.
# Exits non-zero with a message when the browser cannot be installed.
set -uo pipefail

if command -v chromium >/dev/null 2>&1; then
  echo "ensure_chromium: chromium already installed at $(command -v chromium); nothing to do"
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "ensure_chromium: error: chromium is missing and apt-get is not available; install Chromium with your system's package manager so that 'chromium' is on PATH" >&2
  exit 1
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "ensure_chromium: error: chromium is missing and installing it needs root: run 'apt-get update && apt-get install -y chromium' as root" >&2
    exit 1
  fi
fi

log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! { $SUDO apt-get update && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y chromium; } >"$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "ensure_chromium: error: 'apt-get update && apt-get install -y chromium' failed (last lines of its output above); check access to the Debian/Ubuntu package mirror" >&2
  exit 1
fi

if ! command -v chromium >/dev/null 2>&1; then
  echo "ensure_chromium: error: the chromium package installed but no 'chromium' command is on PATH" >&2
  exit 1
fi
echo "ensure_chromium: installed chromium with apt-get ($(command -v chromium))"
