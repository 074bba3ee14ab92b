#!/usr/bin/env bash
# Installs the node tools of the glTF client checks (the Khronos glTF validator, pinned by
# tests/gltf/package-lock.json) into tests/gltf/node_modules with `npm ci`.
# Idempotent and fast when already installed: skips when node_modules matches the lock.
set -euo pipefail
cd "$(dirname "$0")/../tests/gltf"

if ! command -v npm >/dev/null 2>&1; then
  echo "install-node-tools: npm is missing (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
stamp=node_modules/.bsc-lock.sha256
want="$(sha256sum package-lock.json | cut -d' ' -f1)"
if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" && -f node_modules/gltf-validator/package.json ]]; then
  exit 0
fi
echo "installing the glTF validator (npm ci in tests/gltf)"
npm ci --no-audit --no-fund --loglevel=error
echo "$want" >"$stamp"
