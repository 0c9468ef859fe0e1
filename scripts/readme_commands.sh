#!/usr/bin/env bash
# Prints the commands of README.md's sh code blocks in one section, one a line, in order: what
# scripts/fresh-check.sh runs as the quick start and the "install: README usage" test runs as the
# usage examples, so that neither can drift from what the README writes.
# Usage: scripts/readme_commands.sh SECTION [README]   (SECTION: a "## " heading, e.g. "Quick
# start"; README defaults to standard input). Exit 1 when the section holds no command.
set -euo pipefail
section=${1:?usage: readme_commands.sh SECTION [README]}
awk -v want="## $section" '
  /^## / { inside = ($0 == want) }
  inside && /^```/ { code = !code; sh = ($0 ~ /^```sh/); next }
  inside && code && sh && NF { print; found = 1 }
  END { exit !found }' "${2:-/dev/stdin}"
