#!/usr/bin/env bash
# Installs the Debian packages safespeed needs, only those missing, so a fresh machine works
# and a prepared one is not slowed down.
set -euo pipefail
packages=(
  python3-venv            # the project venv
  libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz-subset0 libharfbuzz0b  # WeasyPrint
  poppler-utils           # pdftotext / pdftoppm in the PDF tests
  chromium                # the browser tests (Playwright drives /usr/bin/chromium)
  fonts-noto-cjk          # Japanese glyphs for Chromium in the browser tests
  postgresql              # the server: the tests' database, and initdb/pg_ctl for the fault tests
  postgresql-client       # pg_isready in CI
  wrk                     # HTTP load generator for `make bench` (scripts/bench_http.py)
)
# The browser app's build needs Node.js 20 or newer; machines of this kind ship it. Debian's own
# (18 on bookworm) is the fallback where there is none at all.
command -v node >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
echo "installing system packages: ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
