#!/usr/bin/env bash
# Debian packages the workbench needs: the optional NLP backends build against them (README
# "Solver backends": cyipopt against coinor-libipopt-dev + LAPACK/BLAS, PyNumero's ASL library
# against libamplsolver-dev); each .ci/apt-packages.d/*.txt adds more (one package per line, #
# comments), e.g. the database server and the browser the tests use.
# Idempotent; skips with a message when not root or without apt-get.
set -euo pipefail

PACKAGES=(
    build-essential cmake pkg-config
    coinor-libipopt-dev liblapack-dev libblas-dev libamplsolver-dev
)
shopt -s nullglob
for list in "$(dirname "$0")"/apt-packages.d/*.txt; do
    while read -r package _; do
        [[ -z "$package" || "$package" == \#* ]] || PACKAGES+=("$package")
    done <"$list"
done

if ! command -v apt-get >/dev/null 2>&1; then
    echo "install-system-deps: no apt-get here; skipping (optional backends may be unavailable)"
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "install-system-deps: not root; skipping. As root run: apt-get install ${PACKAGES[*]}"
    exit 0
fi

missing=()
for package in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
        || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "install-system-deps: all present"
    exit 0
fi
echo "install-system-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
