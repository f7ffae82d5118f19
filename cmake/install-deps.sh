#!/usr/bin/env bash
# Installs the Debian packages (and the few PyPI tools) this project needs, skipping
# what is already there. Safe to run repeatedly; needs root or sudo for apt-get.
set -euo pipefail

debs=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libboost-dev
  nlohmann-json3-dev libcli11-dev libtomlplusplus-dev
  python3 python3-pip
  liblcm-dev liblcm-bin libglib2.0-dev can-utils iproute2 kmod
  clang libclang-rt-14-dev
  qemu-system-x86 linux-image-amd64 busybox-static
  cyclonedds-dev cyclonedds-tools libncurses-dev chromium
  libssl-dev openssl
  strace
)

missing=()
for p in "${debs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all Debian packages present"
fi

# cantools decodes candump logs against fsw/interfaces/can/formation.dbc (SIL tests, docs/sil.md).
if ! python3 -c 'import cantools' 2>/dev/null; then
  echo "install-deps: pip install cantools"
  python3 -m pip install --quiet cantools 2>/dev/null ||
    python3 -m pip install --quiet --break-system-packages cantools ||
    echo "install-deps: cantools unavailable; DBC checks will skip"
fi

# atheris (coverage-guided fuzzing of Python, libFuzzer's engine) and coverage.py: the fuzzing of
# ground-report's recording parser and its coverage figures (tests/fuzz, docs/fuzzing.md).
for mod in atheris coverage; do
  if ! python3 -c "import $mod" 2>/dev/null; then
    echo "install-deps: pip install $mod"
    python3 -m pip install --quiet "$mod" 2>/dev/null ||
      python3 -m pip install --quiet --break-system-packages "$mod" ||
      echo "install-deps: $mod unavailable; the recording fuzzer's libFuzzer run / coverage will skip"
  fi
done
# Monte Carlo campaigns (sim/campaign, docs/campaigns.md): Dask runs the SIL runs on a local
# cluster or an existing one; numpy draws the dispersions (SeedSequence streams per run).
# Pinned: the campaign's re-fly is bit for bit only with the same numpy generator.
campaign_pkgs=("dask==2026.11.0" "distributed==2026.11.0" "numpy==2.4.6")
if ! python3 - "${campaign_pkgs[@]}" <<'PY' 2>/dev/null
import importlib.metadata as m, sys
sys.exit(any(m.version(p.split("==")[0]) != p.split("==")[1] for p in sys.argv[1:]))
PY
then
  echo "install-deps: pip install ${campaign_pkgs[*]}"
  python3 -m pip install --quiet "${campaign_pkgs[@]}" 2>/dev/null ||
    python3 -m pip install --quiet --break-system-packages "${campaign_pkgs[@]}" ||
    echo "install-deps: dask/numpy unavailable; the campaign tests will skip"
fi

# The Python cyclonedds binding (ground tests: a telemetry subscriber generated from the IDL).
# It must match the C library (Debian's 0.10.2): the PyPI wheels bundle another version whose
# idlc back end the system idlc cannot load, so build 0.10.2 from source against /usr.
if ! python3 -c 'import importlib.metadata as m, sys; sys.exit(m.version("cyclonedds") != "0.10.2")' 2>/dev/null; then
  echo "install-deps: pip install cyclonedds==0.10.2 (built against the system Cyclone DDS)"
  cdds_home=$(mktemp -d)
  ln -s /usr/include "$cdds_home/include"
  ln -s "/usr/lib/$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)" "$cdds_home/lib"
  ln -s /usr/bin "$cdds_home/bin"
  CYCLONEDDS_HOME="$cdds_home" python3 -m pip install --quiet --no-binary=cyclonedds "cyclonedds==0.10.2" ||
    echo "install-deps: Python cyclonedds unavailable; the Python subscriber test will skip"
  rm -rf "$cdds_home"
fi
