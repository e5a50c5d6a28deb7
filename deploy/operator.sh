#!/usr/bin/env bash
# The operator workstation: teleop-glove, teleop-tracker, teleop-mapper.
#   deploy/operator.sh [--qos FILE] [--domain N] [--peer ADDR] [--duration S] [--log-dir DIR] ...
# Runs until SIGINT/SIGTERM (or --duration), fails loudly if a component dies, stops all
# cleanly, prints where the logs are. Options and their environment variables: --help.
# Two hosts step by step: docs/deploy.md.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
teleop_role operator "$@"
