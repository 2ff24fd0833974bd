# Shared by scripts/demo, scripts/test and .ci/run: install what is missing, configure, build.
# Sourced, not run. Every step is idempotent: a second run installs nothing and rebuilds only
# what changed.

SCENEKB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Debian packages the build needs (README.md names the libraries).
SCENEKB_PACKAGES=(
  cmake make g++ pkg-config gringo
  libboost-graph-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpcl-dev libopencv-dev zlib1g-dev ccache
)
# clang-tidy 22 (bookworm-security) skips the AST of system headers when it matches, which
# makes a unit that includes PCL four times cheaper to check (26 s -> 7 s) than with 14.
# clang 22 cannot parse PCL's I/O headers (Boost 1.74's MPL casts out of an enum's range, a
# hard error since clang 21), so the few units that include them are checked with 14.
SCENEKB_LINT_PACKAGES=(clang-format clang-tidy-14 clang-tidy-22)
SCENEKB_CLANG_TIDY=clang-tidy-22
SCENEKB_CLANG_TIDY_FOR_PCL_IO=clang-tidy-14
# libFuzzer comes with clang's runtime libraries.
SCENEKB_FUZZ_PACKAGES=(clang libclang-rt-14-dev)

# Each line carries the wall-clock time, so a CI log shows what each step cost.
scenekb_log() { printf '\033[1m==> [%s] %s\033[0m\n' "$(date +%T)" "$*" >&2; }

# Installs the given Debian packages that are not installed yet.
scenekb_ensure_packages() {
  local missing=()
  local pkg
  for pkg in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  scenekb_log "installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "need root (or sudo) to install: ${missing[*]}" >&2; return 1; }
    sudo="sudo"
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

# scenekb_build DIR [cmake options...]: configures (first time or when options change) and builds.
scenekb_build() {
  local dir="$1"
  shift
  local options=("$@")
  if [ "${SCENEKB_WERROR:-OFF}" = "ON" ]; then options+=(-DSCENEKB_WERROR=ON); fi
  # ccache: a rebuild of what did not change, here or in another clone (CI clones afresh),
  # costs a lookup. Paths under the repository are made relative, so clones share entries;
  # a unit whose compile command embeds an absolute path (tests' data paths) is rebuilt.
  if command -v ccache >/dev/null; then
    export CCACHE_BASEDIR="$SCENEKB_ROOT" CCACHE_NOHASHDIR=1
    options+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  scenekb_log "configuring $dir"
  cmake -S "$SCENEKB_ROOT" -B "$SCENEKB_ROOT/$dir" "${options[@]}" >/dev/null
  scenekb_log "building $dir"
  cmake --build "$SCENEKB_ROOT/$dir" -j2
}
