#!/usr/bin/env bash
# The project's test command (README, second command). Sets the fixture variables when
# ../shared is beside the checkout, then runs every test of every crate.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -d ../shared ]; then
  export FOM_CORPUS="${FOM_CORPUS:-../shared/foms}"
  export SCXML_W3C="${SCXML_W3C:-../shared/scxml-w3c}"
  export CB3A_SHARED="${CB3A_SHARED:-../shared}"
fi
cargo test --workspace --locked "$@"
