#!/usr/bin/env bash
# Install the Debian packages hormodular needs (KiCad 9, the AVR toolchain, simavr,
# PostgreSQL, Chromium, PrusaSlicer). Idempotent: packages already present are skipped.
set -euo pipefail

need=()
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

base_packages=(gcc-avr avr-libc arduino-core-avr simavr libsimavr-dev libelf-dev prusa-slicer
  postgresql chromium chromium-driver pkg-config g++ make xvfb fonts-dejavu-core systemd
  libegl1 libegl-mesa0 libgl1-mesa-dri)  # the last three: MuJoCo renders headless via EGL
kicad_packages=(kicad kicad-symbols kicad-footprints)

for p in "${base_packages[@]}"; do have "$p" || need+=("$p"); done
kicad_missing=0
for p in "${kicad_packages[@]}"; do have "$p" || kicad_missing=1; done
if [ "$kicad_missing" = 0 ] && ! kicad-cli version 2>/dev/null | grep -q '^9\.'; then
  kicad_missing=1
fi

if [ ${#need[@]} -eq 0 ] && [ "$kicad_missing" = 0 ]; then
  echo "system packages: all present"
  exit 0
fi

if [ "$(id -u)" != 0 ]; then
  echo "error: missing system packages: ${need[*]} ${kicad_missing:+kicad (9, bookworm-backports)}" >&2
  echo "run this script as root (it uses apt-get), or install them yourself" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
if [ "$kicad_missing" = 1 ]; then
  # KiCad 9 lives in bookworm-backports: add that suite beside the existing Debian
  # source, with the same URI and keyring.
  src=/etc/apt/sources.list.d/debian.sources
  bp=/etc/apt/sources.list.d/hormodular-backports.sources
  if [ ! -f "$bp" ]; then
    if [ -f "$src" ]; then
      uri=$(awk '/^URIs:/ {print $2; exit}' "$src")
      key=$(awk '/^Signed-By:/ {print $2; exit}' "$src")
    else
      uri=http://deb.debian.org/debian
      key=/usr/share/keyrings/debian-archive-keyring.gpg
    fi
    printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: %s\n' \
      "$uri" "$key" > "$bp"
  fi
fi
apt-get update -q
if [ ${#need[@]} -gt 0 ]; then
  apt-get install -y -q --no-install-recommends "${need[@]}"
fi
if [ "$kicad_missing" = 1 ]; then
  # Recommends would pull ~5 GB of 3-D models.
  apt-get install -y -q --no-install-recommends -t bookworm-backports "${kicad_packages[@]}"
fi
echo "system packages: installed"
