#!/usr/bin/env bash
# Rewrites README's options table from the command line's definitions
# (tiresweep::cli::reference::options_table) between its markers.
set -euo pipefail
cd "$(dirname "$0")/.."
TIRESWEEP_BLESS=1 cargo test --release --test tests -- cli::readme_options_table_is_generated_and_current --exact
