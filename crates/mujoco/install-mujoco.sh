#!/usr/bin/env bash
# Installs libmujoco 3.17.0 (the version mujoco-rs 7.0.0 binds) from the PyPI
# wheel into TARGET/mujoco (default: the repository's target/), with the
# symlink libmujoco.so that mujoco-rs's build script looks for. Does nothing
# when it is already there. Used by .ci/run and `cargo xtask validate`.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
target="${1:-$root/target}"
dir="$target/mujoco/mujoco"
if [ -f "$dir/libmujoco.so.3.17.0" ] && [ -L "$dir/libmujoco.so" ]; then
    exit 0
fi
python3 -m pip install --quiet --disable-pip-version-check --no-deps \
    --target "$target/mujoco" mujoco==3.17.0
ln -sf libmujoco.so.3.17.0 "$dir/libmujoco.so"
echo "installed libmujoco 3.17.0 into $dir"
