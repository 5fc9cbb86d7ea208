#!/bin/sh
# test_function_length.sh - the tool stays a thin client of the library:
# no function in examples/vvs/*.c is longer than MAX lines (signature to
# closing brace), and every command parses through the one option table
# (no hand-written option loop calling cli_opt / strcmp on argv).
#
# A function is recognised the way the code is formatted (clang-format):
# a header line starting in column 0, the body's braces in column 0.
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
MAX=${VVS_MAX_FUNCTION_LINES:-120}
FAILS=0

long=$(awk -v max="$MAX" '
    /^[A-Za-z_].*\(/ && !/;[ \t]*$/ { head = $0; hline = FNR }
    /^\{/ { start = hline; name = head }
    /^\}/ && start { n = FNR - start + 1; if (n > max) print FILENAME ":" start ": " n " lines: " name; start = 0 }
' "$ROOT"/examples/vvs/*.c)
if [ -n "$long" ]; then
    echo "FAIL: functions longer than $MAX lines:"
    echo "$long" | sed 's/^/    /'
    FAILS=$((FAILS + 1))
fi

loops=$(grep -n 'strcmp(argv\[i\]\|cli_opt(\|define OPT' "$ROOT"/examples/vvs/cmd_*.c "$ROOT"/examples/vvs/source.c || true)
if [ -n "$loops" ]; then
    echo "FAIL: a command parses argv by hand (use cli_parse and an option table):"
    echo "$loops" | sed 's/^/    /'
    FAILS=$((FAILS + 1))
fi

if [ "$FAILS" -eq 0 ]; then
    echo "test_function_length.sh: 2 checks passed, 0 failed"
else
    echo "test_function_length.sh: $FAILS failed"
fi
[ "$FAILS" -eq 0 ]
