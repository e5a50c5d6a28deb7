#!/usr/bin/env bash
# The robot workstation: teleop-hand-sim (the simulated hand at the far end of the CAN bus;
# the bus is UDP on 127.0.0.1, so it runs on the hand server's host), teleop-hand-server,
# teleop-arm-server.
#   deploy/robot.sh [--qos FILE] [--domain N] [--peer ADDR] [--duration S] [--log-dir DIR] ...
# Runs until SIGINT/SIGTERM (or --duration), fails loudly if a component dies, stops all
# cleanly, prints where the logs are. Options and their environment variables: --help.
# Two hosts step by step: docs/deploy.md.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
teleop_role robot "$@"
