#!/usr/bin/env bash
# Proves the README's quick start on a fresh machine: builds a minimal Debian 12 root with
# mmdebstrap (minbase plus git and ca-certificates), clones this repository's committed REF into
# it and runs the quick-start commands exactly as README.md (of that REF) writes them, in order,
# each timed. The root sees nothing of this host but what a fresh machine here would also have:
# the host's local certificate authorities, its npm configuration and NODE_EXTRA_CA_CERTS. The
# Debian mirror comes from the host's apt sources (Debian suites only).
#
#   scripts/fresh-check.sh [REF]      REF: a commit, branch or tag (default HEAD; uncommitted
#                                     changes are not seen)
# Environment: FRESH_ROOT (an empty or missing folder for the root, default a new one under
# /var/tmp), FRESH_KEEP=1 keeps the root afterwards (default: removed). Needs root and mmdebstrap.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
self="$repo/scripts/fresh-check.sh"
suite=bookworm

# The customize hook: mmdebstrap calls this script again with the root's path while /proc, /sys
# and /dev are mounted in it.
if [ "${1:-}" = "--in-root" ]; then
  root=$2
  cp -r /usr/local/share/ca-certificates/. "$root/usr/local/share/ca-certificates/" 2>/dev/null || true
  chroot "$root" update-ca-certificates >/dev/null
  [ -f "$HOME/.npmrc" ] && cp "$HOME/.npmrc" "$root/root/.npmrc"
  [ -n "$FRESH_NPM_GLOBAL" ] && cp "$FRESH_NPM_GLOBAL" "$root/etc/npmrc"
  if [ -n "${NODE_EXTRA_CA_CERTS:-}" ] && [ ! -e "$root$NODE_EXTRA_CA_CERTS" ]; then
    mkdir -p "$root$(dirname "$NODE_EXTRA_CA_CERTS")"
    cp "$NODE_EXTRA_CA_CERTS" "$root$NODE_EXTRA_CA_CERTS"
  fi
  cp "$FRESH_BUNDLE" "$root/root/isokit.bundle"
  cp "$FRESH_COMMANDS" "$root/root/quick-start.txt"
  # A clean environment: nothing of this host's PATH, tools or settings reaches the commands.
  run_env=(env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
    LANG=C.UTF-8 TERM=dumb)
  [ -n "${NODE_EXTRA_CA_CERTS:-}" ] && run_env+=("NODE_EXTRA_CA_CERTS=$NODE_EXTRA_CA_CERTS")
  [ -n "$FRESH_NPM_GLOBAL" ] && run_env+=(NPM_CONFIG_GLOBALCONFIG=/etc/npmrc)
  chroot "$root" "${run_env[@]}" git clone -q -b fresh-check /root/isokit.bundle /root/isokit
  status=0
  while IFS= read -r cmd; do
    echo "fresh-check: \$ $cmd" >&2
    start=$(date +%s)
    rc=0
    chroot "$root" "${run_env[@]}" bash -c "cd /root/isokit && $cmd" < /dev/null || rc=$?
    secs=$(($(date +%s) - start))
    echo "fresh-check: '$cmd' exit $rc after $((secs / 60)) min $((secs % 60)) s" >&2
    [ "$rc" -eq 0 ] || status=1
  done < "$root/root/quick-start.txt"
  exit "$status"
fi

[ "$(id -u)" -eq 0 ] || { echo "fresh-check: needs root (mmdebstrap builds the root as root)" >&2; exit 2; }
command -v mmdebstrap >/dev/null || { echo "fresh-check: needs mmdebstrap (apt-get install mmdebstrap)" >&2; exit 2; }
ref=${1:-HEAD}
commit=$(git -C "$repo" rev-parse --verify "$ref^{commit}") || { echo "fresh-check: no commit '$ref'" >&2; exit 2; }

work=$(mktemp -d /var/tmp/isokit-fresh-check.XXXXXX)
root=${FRESH_ROOT:-$work/root}
cleanup() {
  if [ "${FRESH_KEEP:-0}" = 1 ]; then echo "fresh-check: root kept in $root" >&2; else rm -rf --one-file-system "$root"; fi
  rm -rf "$work"
}
trap cleanup EXIT

# The commit as a bundle the root clones from (a temporary repository names it, so that any
# commit works and this repository's refs stay untouched).
git init -q --bare "$work/ref.git"
git -C "$work/ref.git" fetch -q "$repo" "$commit:refs/heads/fresh-check"
git -C "$work/ref.git" bundle create -q "$work/isokit.bundle" fresh-check
export FRESH_BUNDLE="$work/isokit.bundle"

# The quick-start commands, one a line, as README's "Quick start" section writes them.
git -C "$repo" show "$commit:README.md" | "$repo/scripts/readme_commands.sh" "Quick start" > "$work/quick-start.txt" ||
  { echo "fresh-check: no commands in README's Quick start" >&2; exit 1; }
export FRESH_COMMANDS="$work/quick-start.txt"

# npm's global configuration file, if npm is here and has one.
FRESH_NPM_GLOBAL=""
if command -v npm >/dev/null; then
  g=$(npm config get globalconfig 2>/dev/null || true)
  [ -n "$g" ] && [ -f "$g" ] && FRESH_NPM_GLOBAL=$g
fi
export FRESH_NPM_GLOBAL

# Debian mirrors from the host's apt sources (one-line and deb822 formats), only entries for this
# suite and its updates and security suites, as "deb URI SUITE COMPONENTS" lines.
mirrors=()
while IFS= read -r line; do mirrors+=("$line"); done < <(
  { cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null | sed 's/\[[^]]*\]//' |
      awk '$1 == "deb" { printf "%s %s", $2, $3; for (i = 4; i <= NF; ++i) printf " %s", $i; print "" }' || true
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      awk 'BEGIN { RS = ""; FS = "\n" }
        { t = u = s = c = ""; en = 1
          for (i = 1; i <= NF; ++i) {
            if ($i ~ /^#/) continue
            k = tolower(substr($i, 1, index($i, ":") - 1)); v = substr($i, index($i, ":") + 1)
            if (k == "types") t = v; else if (k == "uris") u = v; else if (k == "suites") s = v
            else if (k == "components") c = v; else if (k == "enabled" && v ~ /no/) en = 0 }
          if (!en || t !~ /(^| )deb( |$)/) next
          nu = split(u, us, " "); ns = split(s, ss, " ")
          for (a = 1; a <= nu; ++a) for (b = 1; b <= ns; ++b) print us[a], ss[b], c }' "$f"
    done
  } | awk -v s="$suite" '$2 == s || $2 == s "-updates" || $2 == s "-security" { $1 = $1; print "deb " $0 }' | sort -u)
[ ${#mirrors[@]} -gt 0 ] || { echo "fresh-check: no $suite entries in /etc/apt sources" >&2; exit 1; }

echo "fresh-check: commit $commit, root $root" >&2
printf 'fresh-check: quick start: %s\n' "$(tr '\n' ';' < "$FRESH_COMMANDS")" >&2
start=$(date +%s)
rc=0
mmdebstrap --mode=root --variant=minbase --include=git,ca-certificates \
  --customize-hook="\"$self\" --in-root \"\$1\"" "$suite" "$root" "${mirrors[@]}" || rc=$?
secs=$(($(date +%s) - start))
if [ "$rc" -eq 0 ]; then
  echo "fresh-check: passed in $((secs / 60)) min $((secs % 60)) s" >&2
else
  echo "fresh-check: FAILED (exit $rc) after $((secs / 60)) min $((secs % 60)) s" >&2
fi
exit "$rc"
