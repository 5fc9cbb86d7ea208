#!/bin/sh
# test_outputs.sh - what the vvs tool's -o / --truth do to what is already
# at the path (src/host/atomic_file.c), for the points writer
# (`vvs synth`), the camera writer (synth --truth, calibrate) and the image
# writer (`vvs render`):
# - a character device (a private mknod'ed /dev/null and /dev/full; root
#   only, skipped otherwise) is written through and stays a device; a write
#   that fails on it is exit 2 with "write failed";
# - a FIFO is written through to its reader (a background cat), byte for
#   byte what a regular file gets, and stays a FIFO;
# - a symlink stays a symlink and its final target gets the data (created
#   when the link dangles), no temporary file left in either directory;
# - '-' is standard output (the report moves to standard error), no file
#   named '-' appears; two outputs on '-' are refused; /dev/fd/1 on a pipe
#   writes into the pipe;
# - a directory or a socket is refused (exit 2, says which), left as it was.
# Everything that could block on a FIFO runs under `timeout`.
#
# Env: VVS_CLI (the built tool), VVS_BUILDDIR (scratch space).
set -u
. "$(dirname "$0")/../support/check.sh"

CLI=${VVS_CLI:?set VVS_CLI to the vvs tool}
BD=${VVS_BUILDDIR:-build}
PY=/usr/bin/python3
FIFO_TIMEOUT=20 # seconds; a reader or writer blocked longer is a failure
FAILS=0
CHECKS=0

# absolute paths: everything runs in the scratch directory, where a file
# named '-' would appear
CLI="$(cd "$(dirname "$CLI")" && pwd)/$(basename "$CLI")"
mkdir -p "$BD" || exit 1
T="$(cd "$BD" && pwd)/outputs-test.$$"
rm -rf "$T"
mkdir -p "$T" && cd "$T" || exit 1
trap 'rm -rf "$T"' EXIT INT TERM

# check NAME CMD... : CMD succeeds (a test(1) expression, cmp, ...)
check() {
    c_name=$1
    shift
    if "$@"; then ok; else fail "$c_name: $*"; fi
}



# no_tmp NAME DIR : no temporary file left in DIR
no_tmp() {
    if ls -a "$2" | grep -q '\.tmp'; then
        fail "$1: temporary file left in $2: $(ls -a "$2" | grep '\.tmp')"
    else
        ok
    fi
}

B=chessboard:9x6:0.025
# synth_to PATH / render_to PATH / truth_to PATH: the same bytes every time;
# the tool runs under $W (a `timeout` in the FIFO cases)
W=
synth_to() { $W "$CLI" synth --views 1 -o "$1"; }
render_to() { $W "$CLI" render --target $B --camera "$T/lens.yaml" --look 0.5,10,0 -o "$1"; }
truth_to() { $W "$CLI" synth --views 1 -o "$T/scratch.pts" --truth "$1"; }

# what a regular file gets
run ref_synth 0 "$CLI" synth --views 1 -o "$T/ref.pts" --truth "$T/lens.yaml" || exit 1
run ref_render 0 render_to "$T/ref.pgm" || exit 1
cp "$T/lens.yaml" "$T/ref.yaml"

# --- character devices ------------------------------------------------------
if mknod "$T/null" c 1 3 2>/dev/null && mknod "$T/full" c 1 7 2>/dev/null; then
    run dev_synth 0 synth_to "$T/null"
    check dev_synth test -c "$T/null"
    run dev_render 0 render_to "$T/null"
    check dev_render test -c "$T/null"
    run dev_truth 0 truth_to "$T/null"
    check dev_truth test -c "$T/null"
    run dev_full 2 synth_to "$T/full"
    expect_in "$T/dev_full.err" "write failed" dev_full
    check dev_full test -c "$T/full"
    ln -s null "$T/null_link"
    run dev_link 0 render_to "$T/null_link"
    check dev_link test -L "$T/null_link"
    check dev_link test -c "$T/null"
    no_tmp dev "$T"
    rm -f "$T/null" "$T/full" "$T/null_link"
else
    echo "SKIP: device cases: mknod needs root (CAP_MKNOD)"
fi

# --- FIFOs ------------------------------------------------------------------
# fifo_case NAME WRITER REFERENCE : a background reader gets what a file gets
fifo_case() {
    f_fifo="$T/$1.fifo"
    mkfifo "$f_fifo" || { fail "$1: mkfifo"; return; }
    timeout $FIFO_TIMEOUT cat "$f_fifo" >"$T/$1.got" &
    f_reader=$!
    W="timeout $FIFO_TIMEOUT"
    run "$1" 0 "$2" "$f_fifo"
    W=
    # the old behaviour renamed a file over the FIFO: the reader would wait
    test -p "$f_fifo" || kill "$f_reader" 2>/dev/null
    wait "$f_reader"
    check "$1" test -p "$f_fifo"
    check "$1" cmp -s "$T/$1.got" "$3"
    rm -f "$f_fifo"
}
fifo_case fifo_synth synth_to "$T/ref.pts"
fifo_case fifo_render render_to "$T/ref.pgm"
fifo_case fifo_truth truth_to "$T/ref.yaml"
no_tmp fifo "$T"

# --- symlinks ---------------------------------------------------------------
mkdir "$T/sub"
echo old >"$T/sub/real.pts"
ln -s ../sub/real.pts "$T/sub/mid.pts"
ln -s sub/mid.pts "$T/link.pts"
run link_synth 0 synth_to "$T/link.pts"
check link_synth test -L "$T/link.pts"
check link_synth test -L "$T/sub/mid.pts"
check link_synth test "$(readlink "$T/link.pts")" = sub/mid.pts
check link_synth test ! -L "$T/sub/real.pts"
check link_synth test -f "$T/sub/real.pts"
check link_synth cmp -s "$T/sub/real.pts" "$T/ref.pts"
ln -s sub/lens.yaml "$T/lens_link.yaml"
run link_truth 0 truth_to "$T/lens_link.yaml"
check link_truth test -L "$T/lens_link.yaml"
check link_truth cmp -s "$T/sub/lens.yaml" "$T/ref.yaml"
ln -s sub/new.pgm "$T/dangle.pgm"
run link_dangling 0 render_to "$T/dangle.pgm"
check link_dangling test -L "$T/dangle.pgm"
check link_dangling cmp -s "$T/sub/new.pgm" "$T/ref.pgm"
if render_to "$T/probe.png" >/dev/null 2>&1; then
    ln -s sub/frame.png "$T/frame_link.png"
    run link_png 0 render_to "$T/frame_link.png"
    check link_png test -L "$T/frame_link.png"
    check link_png cmp -s "$T/sub/frame.png" "$T/probe.png"
else
    echo "SKIP: PNG through a symlink: this build does not write PNG"
fi
no_tmp link "$T"
no_tmp link "$T/sub"

# --- '-': standard output ---------------------------------------------------
run std_synth 0 synth_to -
check std_synth cmp -s "$T/std_synth.out" "$T/ref.pts"
check std_synth test ! -s "$T/std_synth.err"
run std_render 0 render_to -
check std_render cmp -s "$T/std_render.out" "$T/ref.pgm"
expect_in "$T/std_render.err" "render: -" std_render
run std_truth 0 truth_to -
check std_truth cmp -s "$T/std_truth.out" "$T/ref.yaml"
run std_json 0 "$CLI" synth --views 1 -o - --json
check std_json cmp -s "$T/std_json.out" "$T/ref.pts"
expect_in "$T/std_json.err" '"intrinsics"' std_json
"$CLI" synth --views 4 --noise 0 -o "$T/four.pts" >/dev/null 2>&1
run std_calibrate 0 "$CLI" calibrate --points "$T/four.pts" --model brown:k1k2 -o -
expect_in "$T/std_calibrate.out" "%YAML:1.0" std_calibrate
expect_in "$T/std_calibrate.err" "calibrate: ok" std_calibrate
grep -q "wrote" "$T/std_calibrate.err" && fail "std_calibrate: says it wrote '-'" || ok
check std_cwd test ! -e "$T/-"
# /dev/fd/1 on a pipe: a link to "pipe:[N]", no path; the pipe is written
if [ -e /dev/fd/1 ]; then
    (synth_to /dev/fd/1 2>"$T/std_fd.err"; echo $? >"$T/std_fd.rc") | cat >"$T/std_fd.out"
    check std_fd test "$(cat "$T/std_fd.rc")" = 0
    check std_fd cmp -s "$T/std_fd.out" "$T/ref.pts"
else
    echo "SKIP: /dev/fd/1 on a pipe: no /dev/fd"
fi
run std_twice 2 "$CLI" synth --views 1 -o - --truth -
expect_in "$T/std_twice.err" "only one output" std_twice
check std_twice test ! -s "$T/std_twice.out"

# --- what cannot be written -------------------------------------------------
mkdir "$T/dir"
run dir_synth 2 synth_to "$T/dir"
expect_in "$T/dir_synth.err" "is a directory" dir_synth
check dir_synth test -d "$T/dir"
check dir_synth test -z "$(ls -A "$T/dir")"
if [ -x "$PY" ] && "$PY" -c 'import socket, sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])' \
    "$T/sock" 2>/dev/null; then
    run sock_render 2 render_to "$T/sock"
    expect_in "$T/sock_render.err" "is a socket" sock_render
    check sock_render test -S "$T/sock"
else
    echo "SKIP: socket case: $PY cannot bind a Unix socket"
fi
no_tmp refused "$T"

echo "test_outputs.sh: $CHECKS checks passed, $FAILS failed"
[ "$FAILS" -eq 0 ]
