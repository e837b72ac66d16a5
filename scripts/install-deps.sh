#!/usr/bin/env bash
# Installs, from Debian's packages, only what shearlab needs and is missing.
# Idempotent: a second run installs nothing and does not touch the network.
#   scripts/install-deps.sh          build + run dependencies
#   scripts/install-deps.sh --test   also what the tests start (Slurm, munge, Chromium)
set -euo pipefail

build_pkgs=(build-essential cmake pkg-config git
  libeigen3-dev libsqlite3-dev sqlite3 nlohmann-json3-dev libhdf5-dev
  libopencv-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev gnuplot-nox)
test_pkgs=(slurm-wlm munge chromium)

want=("${build_pkgs[@]}")
[[ "${1:-}" == "--test" ]] && want+=("${test_pkgs[@]}")

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo_cmd=()
[[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive

# apt-get update only when some package has no install candidate (a fresh image
# without package lists); otherwise the cached lists suffice.
need_update=0
for p in "${missing[@]}"; do
  cand=$(apt-cache policy "$p" 2>/dev/null | awk '/Candidate:/ {print $2}')
  if [[ -z "$cand" || "$cand" == "(none)" ]]; then need_update=1; break; fi
done
if [[ $need_update -eq 1 ]]; then
  "${sudo_cmd[@]}" apt-get update -qq
fi
echo "installing: ${missing[*]}" >&2
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
