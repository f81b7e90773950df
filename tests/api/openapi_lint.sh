#!/bin/sh
# Lints the OpenAPI documents `porodem openapi` prints (what /api/v1/openapi.json serves, with
# a token and, --no-token, without) with Redocly CLI's recommended rules; fails on any error.
#   openapi_lint.sh PORODEM REDOCLY CONFIG OUTDIR
set -eu
porodem=$1 redocly=$2 config=$3 out=$4
if [ ! -x "$redocly" ]; then
  echo "openapi_lint: $redocly is missing (web/: npm ci installs @redocly/cli)" >&2
  exit 1
fi
mkdir -p "$out"
"$porodem" openapi > "$out/openapi.json"
"$porodem" openapi --no-token > "$out/openapi-no-token.json"
# No telemetry and no update check: the test runs offline.
for document in "$out/openapi.json" "$out/openapi-no-token.json"; do
  REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true \
    "$redocly" lint --config "$config" --format stylish "$document"
done
