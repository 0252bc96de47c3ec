#!/usr/bin/env bash
# Installs the Python side (training/): Debian's PyTorch 1.13, numpy and pytest. Kept apart from
# install-deps.sh so that building and testing the C++ never needs PyTorch. Idempotent.
# Use Debian's interpreter, /usr/bin/python3: a python3 earlier on PATH (pyenv) does not see
# Debian's dist-packages.
set -euo pipefail
packages=(python3 python3-torch python3-numpy python3-sklearn python3-pytest)
source "$(dirname "$0")/lib/apt-install.sh"
apt_install install-training-deps "${packages[@]}"
