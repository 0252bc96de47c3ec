#!/usr/bin/env bash
# Installs the Python side (training/): Debian's PyTorch 1.13, numpy and pytest. Kept apart from
# install-deps.sh so that building and testing the C++ never needs PyTorch. Idempotent.
# Use Debian's interpreter, /usr/bin/python3: a python3 earlier on PATH (pyenv) does not see
# Debian's dist-packages.
set -euo pipefail
packages=(python3 python3-torch python3-numpy python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-training-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-training-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
