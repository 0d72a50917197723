#!/usr/bin/env bash
# Install the Debian packages granseg needs, only those that are missing.
#
#   scripts/install-deps.sh              install what is missing (quiet if nothing is)
#   scripts/install-deps.sh --check      only report; exit 1 if something is missing
#   scripts/install-deps.sh --with-peers also the peer codes used by bench/ (lammps)
#
# Options combine: `--check --with-peers` checks the peers too.
set -euo pipefail

packages=(build-essential cmake pkg-config git libeigen3-dev libboost-test-dev
          libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev libgsl-dev
          libcgal-dev gnuplot-nox voro++)  # voro++: the compacity cross-check
peer_packages=(lammps time)   # lammps brings mpirun through mpi-default-bin; GNU time measures peak memory

check_only=0
for arg in "$@"; do
  case "$arg" in
    --check) check_only=1 ;;
    --with-peers) packages+=("${peer_packages[@]}") ;;
    -h|--help) sed -n '2,8s/^# \{0,1\}//p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-deps.sh: dpkg-query not found; this script supports Debian/Ubuntu only." >&2
  echo "Needed packages: ${packages[*]}" >&2
  exit 1
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $check_only -eq 1 ]]; then
  echo "install-deps.sh: missing Debian packages: ${missing[*]}"
  exit 1
fi

if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps.sh: not root and sudo is not available." >&2
  echo "Install these packages as root, then rerun:" >&2
  echo "  apt-get install ${missing[*]}" >&2
  exit 1
fi

echo "install-deps.sh: installing ${missing[*]}"
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -q --no-install-recommends "${missing[@]}"
