#!/usr/bin/env bash
# Installs every Debian 12 package that building and testing stitchlab needs. Idempotent: packages
# already present are skipped, so a second run performs no apt-get call at all.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format openssl
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libsqlite3-dev libssl-dev libabsl-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libbullet-dev libcairo2-dev
  libtorch-dev libopenblas0-openmp libdnnl-dev
  python3-numpy python3-grpcio python3-protobuf python3-pandas python3-yaml
  python3-matplotlib python3-websocket chromium
  slurmctld slurmd slurm-client munge clang
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
