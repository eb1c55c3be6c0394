#!/bin/sh
# repl_pty.sh - drive the mavuq shell through a pseudo-terminal (tmux):
# multi-line input, pretty printing, TAB completion, Ctrl-C during an
# ensemble, _PROMPT and _PROMPT2, the history file.
#
#   sh repl_pty.sh path/to/mavuq
#
# Exits 0 when every check passed; otherwise prints the pane and exits 1.

set -u
prog=${1:?usage: repl_pty.sh path/to/mavuq}
command -v tmux >/dev/null 2>&1 || { echo "FAIL: tmux is not installed"; exit 1; }
sock=mavuq-test-$$
sess=repl
tmp=$(mktemp -d) || exit 1
hist=$tmp/history
sockpath=
step=start

# cleanup: stop the tmux server, remove its socket and the temporary files.
cleanup() {
    tmux -L "$sock" kill-server 2>/dev/null
    [ -n "$sockpath" ] && rm -f "$sockpath"
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' HUP INT PIPE TERM

# capture: write the pane and its scrollback, wrapped lines joined and
# trailing blanks removed.
capture() {
    tmux -L "$sock" capture-pane -p -J -S - -t "$sess" 2>/dev/null \
        | sed 's/[[:space:]]*$//'
}

# fail MESSAGE: say what failed, show the pane, exit 1.
fail() {
    echo "FAIL: $step: $1"
    echo "---- pane ----"
    capture
    echo "--------------"
    exit 1
}

# type TEXT: type TEXT literally, without Enter.
type_text() {
    tmux -L "$sock" send-keys -t "$sess" -l "$1" || fail "cannot send keys"
}

# key KEY...: press tmux keys (Enter, Tab, C-c, C-d).
key() {
    tmux -L "$sock" send-keys -t "$sess" "$@" || fail "cannot send keys"
}

# line TEXT: type TEXT and Enter.
line() {
    type_text "$1"
    key Enter
}

# wait_for DESCRIPTION COMMAND...: poll (for at most 20 s) until COMMAND,
# reading the pane (capture) on stdin, succeeds.
wait_for() {
    desc=$1
    shift
    i=0
    while [ "$i" -lt 100 ]; do
        capture >"$tmp/pane" && "$@" <"$tmp/pane" && { echo "ok: $desc"; return 0; }
        sleep 0.2
        i=$((i + 1))
    done
    fail "timed out waiting for: $desc"
}

# has_line TEXT: is TEXT a whole line of stdin?
has_line() {
    grep -qxF -- "$1"
}

# after_last_then_prompt PATTERN TEXT: after the last line containing PATTERN,
# does TEXT appear, and is the last non-empty line a bare prompt?
after_last_then_prompt() {
    awk -v pat="$1" -v want="$2" '
        index($0, pat) { seen = 1; found = 0; next }
        seen && index($0, want) { found = 1 }
        NF { last = $0 }
        END { exit !(seen && found && last == "mavuq>") }'
}

unset TMUX
printf 'set-option -g remain-on-exit on\nset-option -g history-limit 5000\n' >"$tmp/tmux.conf"

# start_shell: start the shell in a new session $sess. Its pane runs a sh
# that runs the shell and then prints its exit status (tmux itself may be
# slow to collect it); the trap keeps that sh alive through Ctrl-C.
start_shell() {
    # shellcheck disable=SC2016 # the inner sh expands $1, $2 and $?
    tmux -L "$sock" -f "$tmp/tmux.conf" new-session -d -s "$sess" -x 200 -y 50 \
        sh -c 'trap : INT; unset MAVUQ_INIT; MAVUQ_HISTORY=$1 INPUTRC=/dev/null "$2"
               echo "mavuq exited with status $?"' sh "$hist" "$prog" \
        || fail "tmux cannot start the shell"
    sockpath=$(tmux -L "$sock" display-message -p "#{socket_path}")
    wait_for "the first prompt" has_line "mavuq>"
}

# end_shell: press Ctrl-D and check that the shell exits with status 0.
end_shell() {
    key C-d
    wait_for "Ctrl-D ends the shell" grep -q "^mavuq exited with status"
    capture | has_line "mavuq exited with status 0" || fail "the shell's exit status is not 0"
    echo "ok: the shell exited with status 0"
}

step="starting the shell"
start_shell

step="multi-line function"
line "function twice(x)"
wait_for "the continuation prompt" has_line "   >>"
line "return 2 * x"
line "end"
line "twice(21)"
wait_for "twice(21) shows 42" has_line "42"

step="pretty printing"
line "{1, 2, {a = 3}}"
wait_for "{1, 2, {a = 3}} is shown as a constructor" has_line "{1, 2, {a = 3}}"

step="completion of a global table's field"
type_text 'string.for'
key Tab
type_text '("<%d>", 7)'
key Enter
wait_for "string.for<Tab> completes to string.format" \
    has_line 'mavuq> string.format("<%d>", 7)'
wait_for "string.format runs" has_line "<7>"

step="completion through __complete"
line 't = setmetatable({}, { __complete = function() return { "alpha", "beta" } end })'
type_text 't.al'
key Tab
key Enter
wait_for "t.al<Tab> completes to t.alpha" has_line "mavuq> t.alpha"

step="completion of a method"
line "q = uq.plant.quadrotor {}"
line "s = uq.scenario { plant = q, controller = uq.controller.openloop {}, duration = 1 }"
type_text "r = s:r"
key Tab
type_text "()"
key Enter
line 'print("isrun", tostring(r):match("^run") ~= nil)'
wait_for "s:r<Tab> completes to s:run and r is a run" grep -Eqx "isrun +true"

step="Ctrl-C during an ensemble"
line "xi = uq.normal(0, 1)"
line "g = uq.disturbance.sine_gust { amplitude = { 0.2 + 0.1 * xi, 0.2, 0.2 } }"
line "m = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.mpc {}, disturbance = g, waypoints = { {1,1,0}, {1,1,1} }, speed = 1 }"
line "mc = m:montecarlo { samples = 200000, outputs = {} }"
wait_for "the ensemble starts" grep -qF "mavuq> mc = m:montecarlo"
sleep 2
key C-c
wait_for "Ctrl-C says how many samples were done, and a fresh prompt" \
    after_last_then_prompt "m:montecarlo" "scenario:montecarlo: interrupted after"
capture | grep -Eq "^scenario:montecarlo: interrupted after [0-9]+ of 200000 samples; the result holds them$" \
    || fail "the note of mavuq(7) is not shown"
line 'print(mc.status, mc.done < mc.samples)'
wait_for "the assignment kept the samples done (mavuq(7)'s session)" grep -Eqx "interrupted +true"
line 'print("queries", mc.done > 0, mc:mean("rmse_x") > 0)'
wait_for "queries work on them" grep -Eqx "queries +true +true"
line 'print("alive", twice(4))'
wait_for "the session goes on with its state" grep -Eqx "alive +8"

step="prompts from _PROMPT and _PROMPT2"
line '_PROMPT, _PROMPT2 = "uq$ ", "uq+ "'
line "do"
wait_for "_PROMPT2 is the continuation prompt" has_line "uq+"
line "end"
wait_for "_PROMPT is the prompt" has_line "uq$"

step="end of the session"
end_shell
grep -qxF "twice(21)" "$hist" 2>/dev/null || fail "the history file lacks twice(21)"
echo "ok: the history file holds twice(21)"

step="history of the last session"
sess=again
start_shell
key Up
wait_for "Up recalls the last line of the last session" has_line "mavuq> end"
key C-u
end_shell
echo "all checks passed"
