#!/usr/bin/env bash
# Lints openapi.yaml with a real OpenAPI validator (@apidevtools/swagger-parser, installed with npm
# into the build tree on first use) and writes the dereferenced schemas for test_openapi_live.
# Usage: openapi_lint.sh <source dir> <build dir>
set -euo pipefail
src=$1
out=$2
tools="$out/openapi-tools"
if [ ! -f "$tools/node_modules/@apidevtools/swagger-parser/package.json" ]; then
  mkdir -p "$tools"
  npm install --prefix "$tools" --no-audit --no-fund --no-save --loglevel=error \
    @apidevtools/swagger-parser@13.1.0 >/dev/null
fi
NODE_PATH="$tools/node_modules" node "$src/tests/server/openapi_lint.cjs" "$src/openapi.yaml" \
  "$out/openapi-schemas.json"
