# Shared by the scripted tests of the out-of-core modes (tests/stream, tests/mpi): sourced once
# `work` (the test folder) and `out` (this test's scratch folder, created) are set.
fail() { echo "FAIL: $*"; exit 1; }
sha() { sha256sum "$1" | cut -d' ' -f1; }
js() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }
# expect CODE PATTERN COMMAND...: the command exits with CODE and its stderr matches PATTERN.
expect() {
  code=$1 pattern=$2
  shift 2
  set +e
  "$@" > "$out/stdout" 2> "$out/stderr"
  got=$?
  set -e
  test $got -eq "$code" || { cat "$out/stderr"; fail "exit $got, expected $code: $*"; }
  grep -q -- "$pattern" "$out/stderr" || { cat "$out/stderr"; fail "message lacks '$pattern': $*"; }
}
# stream_case CASE: sets vol, iso and raw (the raw-file options) for a stream_fixtures volume.
stream_case() {
  case $1 in
    blobs) vol="$work/volumes/blobs.nrrd"; iso=8000; raw="" ;;
    waves) vol="$work/volumes/waves.raw"; iso=0.2; raw="--dims 64,64,1000 --type f32 --spacing 1,1,0.5" ;;
    grains) vol="$work/volumes/grains.nrrd"; iso=128; raw="" ;;
    *) echo "unknown case $1"; exit 2 ;;
  esac
}
