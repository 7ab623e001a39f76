#!/usr/bin/env bash
# apt-ensure.sh PACKAGE...: installs the Debian packages among PACKAGE... that are not installed.
# Idempotent and fast when everything is present: dpkg is asked first, apt only when something is
# missing. As root (CI: fresh Debian 12) or through sudo. The one installer behind every
# toolchain/install-*-deps.sh (host build, flight targets, fuzz, coverage).
set -euo pipefail

missing=()
for p in "$@"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "$(basename "$0"): installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "$(basename "$0"): done" >&2
