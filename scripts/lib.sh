# Shared set-up for scripts/figures and scripts/test: system packages, the Python virtual
# environment and the CMake build, each done only when missing or out of date. Sourced, not
# run; every path is relative to the repository, never to the caller's directory.

TRACKLAB_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
TRACKLAB_BUILD="$TRACKLAB_ROOT/build"
TRACKLAB_VENV="$TRACKLAB_ROOT/.venv"
TRACKLAB_PYTHON="$TRACKLAB_VENV/bin/python"

# Debian 12 packages the build, the tests and the figure scripts need.
TRACKLAB_PACKAGES=(build-essential cmake pkg-config pocl-opencl-icd ocl-icd-opencl-dev
    opencl-headers clinfo libopenexr-dev librandom123-dev libpng-dev python3 python3-venv)

say() { echo "tracklab setup: $*" >&2; }

install_packages() {
    local missing=()
    for package in "${TRACKLAB_PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
            missing+=("$package")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    say "installing ${missing[*]}"
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || {
            say "need root (or sudo) to install: ${missing[*]}"
            return 1
        }
        sudo=(sudo)
    fi
    "${sudo[@]}" apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq \
            "${missing[@]}" >/dev/null
}

# The virtual environment is rebuilt when scripts/requirements.txt changes.
python_env() {
    local requirements="$TRACKLAB_ROOT/scripts/requirements.txt"
    local stamp="$TRACKLAB_VENV/.requirements"
    if [ -x "$TRACKLAB_PYTHON" ] && cmp -s "$requirements" "$stamp"; then
        return 0
    fi
    say "creating the Python environment in .venv"
    rm -rf "$TRACKLAB_VENV"
    /usr/bin/python3 -m venv "$TRACKLAB_VENV" &&
        "$TRACKLAB_PYTHON" -m pip install -q --disable-pip-version-check -r "$requirements" &&
        cp "$requirements" "$stamp"
}

build() {
    cmake -S "$TRACKLAB_ROOT" -B "$TRACKLAB_BUILD" -DCMAKE_BUILD_TYPE=Release \
        -DTRACKLAB_PYTHON="$TRACKLAB_PYTHON" >/dev/null &&
        cmake --build "$TRACKLAB_BUILD" --parallel "$(nproc)" -- --no-print-directory >/dev/null
}

setup() {
    install_packages || { say "installing packages failed"; exit 1; }
    python_env || { say "creating the Python environment failed"; exit 1; }
    build || { say "the build failed (rerun: cmake --build build)"; exit 1; }
}
