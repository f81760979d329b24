#!/usr/bin/env bash
# Installs every Debian package think2sing needs to build, test and run.
# Idempotent: packages already present are not reinstalled and `apt-get update`
# runs at most once per invocation (and not at all when nothing is missing).
# Works as root; uses sudo otherwise.
#
#   scripts/setup.sh            install build + test + run dependencies
#   scripts/setup.sh --check-blas BINARY
#                               fail loudly unless BINARY resolves BLAS to OpenBLAS
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git
  # deep learning (CPU); OpenBLAS with OpenMP threads instead of reference BLAS
  libtorch-dev libopenblas0-openmp libgloo-dev
  # audio
  libsndfile1-dev libsamplerate0-dev libaubio-dev libfftw3-dev librubberband-dev sox
  # video
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  # captions in any language: FreeType and DejaVu Sans
  libfreetype-dev fonts-dejavu-core
  # storage, HTTP, JSON, CLI, formatting, linear algebra, compression
  libsqlite3-dev libcpp-httplib-dev libssl-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libeigen3-dev zlib1g-dev
  # glTF avatars (export --avatar): tinygltf reads and checks them
  libtinygltf-dev
  # the preview's lighter mesh of the scanned head (head/preview-mesh.h): meshoptimizer's simplifier
  libmeshoptimizer-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-numpy python3-scipy ffmpeg
  # fuzzing (make fuzz: clang's libFuzzer and sanitizer runtimes)
  clang libclang-rt-14-dev
  # the synthetic corpus: singing voices, the CMU pronouncing dictionary, and a General MIDI band
  # (FluidR3 as well: the beat test renders a drummer's groove through both SoundFonts)
  festival festvox-kallpc16k festvox-kdlpc16k festlex-cmu fluidsynth timgm6mb-soundfont fluid-soundfont-gm
  # the lyrics' phonemes in any language (lyrics/phonemes.h): espeak-ng's grapheme-to-phoneme rules
  libespeak-ng-dev espeak-ng-data
  # glTF export checks (tests/export/js: glTF-Validator, three.js in headless Chromium; node >= 18,
  # so Debian's own nodejs 18 does: playwright-core is pinned to 1.61, the last for node 18)
  nodejs chromium
)

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

check_blas() {
  local bin="$1"
  if [ ! -x "$bin" ]; then
    echo "setup: error: '$bin' does not exist; build first" >&2
    exit 1
  fi
  # Resolve every BLAS library the binary loads (through the alternatives symlinks).
  local blas resolved=""
  blas=$(ldd "$bin" | awk '/libblas|openblas/ {print $3}')
  for lib in $blas; do resolved+="$(readlink -f "$lib") "; done
  if ! grep -q openblas <<<"$resolved" || grep -qE '/blas/libblas' <<<"$resolved"; then
    echo "setup: error: '$bin' does not resolve BLAS to OpenBLAS:" >&2
    echo "  ${resolved:-(no BLAS library linked)}" >&2
    echo "setup: install libopenblas0-openmp and select it:" >&2
    echo "  update-alternatives --set libblas.so.3-x86_64-linux-gnu /usr/lib/x86_64-linux-gnu/openblas-openmp/libblas.so.3" >&2
    exit 1
  fi
  echo "setup: BLAS ok: $resolved" >&2
}

if [ "${1:-}" = "--check-blas" ]; then
  check_blas "${2:?usage: setup.sh --check-blas BINARY}"
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages present" >&2
fi

# npm: NodeSource's nodejs (node 20+) bundles it; Debian's nodejs 18 does not, and its `npm`
# package conflicts with NodeSource's, so it is added only where the command is missing.
if ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing Debian's npm (nodejs $(node --version 2>/dev/null) has none)" >&2
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq npm
fi

# Prefer OpenBLAS (OpenMP) over the reference BLAS that libtorch's dependencies may pull in.
openblas=/usr/lib/x86_64-linux-gnu/openblas-openmp/libblas.so.3
if [ -e "$openblas" ]; then
  current=$(update-alternatives --query libblas.so.3-x86_64-linux-gnu 2>/dev/null | awk '/^Value:/{print $2}')
  if [ "$current" != "$openblas" ]; then
    as_root update-alternatives --set libblas.so.3-x86_64-linux-gnu "$openblas" >/dev/null
  fi
  lapack=/usr/lib/x86_64-linux-gnu/openblas-openmp/liblapack.so.3
  if [ -e "$lapack" ]; then
    current=$(update-alternatives --query liblapack.so.3-x86_64-linux-gnu 2>/dev/null | awk '/^Value:/{print $2}')
    if [ "$current" != "$lapack" ]; then
      as_root update-alternatives --set liblapack.so.3-x86_64-linux-gnu "$lapack" >/dev/null
    fi
  fi
fi

# npm packages of the browser-side checks (glTF-Validator, three.js, playwright-core) and of the
# studio page (web/: three.js, Vite), pinned by package-lock.json; `npm ci` only when the lock
# changed since the last install.
root="$(cd "$(dirname "$0")/.." && pwd)"
for js in "$root/tests/export/js" "$root/web"; do
  if [ ! -f "$js/node_modules/.package-lock.json" ] || ! cmp -s "$js/package-lock.json" "$js/node_modules/.t2s-installed-lock"; then
    echo "setup: npm ci in ${js#"$root"/}" >&2
    npm ci --prefix "$js" --no-audit --no-fund --loglevel=error
    cp "$js/package-lock.json" "$js/node_modules/.t2s-installed-lock"
  fi
done
