# Shared by scripts/demo, scripts/test and scripts/bench: Debian packages and data paths.
# Sourced, not run.

# Debian 12 packages film's build, tests, tools and peers need.
FILM_PACKAGES=(
  cmake g++ make pkgconf
  libeigen3-dev xtensor-dev xtl-dev
  catch2 libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libstb-dev
  python3 python3-numpy python3-scipy python3-skimage python3-scikit-fmm python3-torch
)

# The second compiler, which scripts/test's sanitizer pass builds with: clang 14 and its
# sanitizer runtimes (only recommended by clang, so named here).
FILM_TEST_PACKAGES=(clang libclang-rt-14-dev)

# Installs whichever of FILM_PACKAGES and the packages named as arguments is missing (quiet when
# all are present). Needs root.
film_ensure_packages() {
  local missing=() p
  for p in "${FILM_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "film: installing missing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { echo "film: need root (or sudo) to apt-get install ${missing[*]}" >&2; return 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# Points the tests at ../shared/data when it exists (and the variables are not already set).
film_export_data() {
  local root=$1 shared
  shared=$(cd "$root/.." && pwd)/shared/data
  if [ -z "${FILM_DATA:-}" ] && [ -d "$shared/film" ]; then export FILM_DATA="$shared/film"; fi
  if [ -z "${FILM_ALFRED_DATA:-}" ] && [ -d "$shared/alfred" ]; then export FILM_ALFRED_DATA="$shared/alfred"; fi
  if [ -z "${FILM_PROMPTER_DATA:-}" ] && [ -d "$shared/prompter" ]; then export FILM_PROMPTER_DATA="$shared/prompter"; fi
  echo "film: FILM_DATA=${FILM_DATA:-<unset: data-dependent tests skip>}"
  echo "film: FILM_ALFRED_DATA=${FILM_ALFRED_DATA:-<unset: data-dependent tests skip>}"
}

film_jobs() { nproc 2>/dev/null || echo 2; }
