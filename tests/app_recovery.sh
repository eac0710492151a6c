#!/usr/bin/env bash
# Crash recovery in the real app under Xvfb: the default flower, K pressed (an unsaved
# edit: collision detection on) and the title marked unsaved; within a few seconds a
# recovery file holding the edit is written under $XDG_STATE_HOME/anthesis. The app is then
# killed (SIGKILL, mid-edit: nothing of it runs at exit). The next start finds the file,
# says so, and with --restore takes it back: its state at frame 30 is the state
# anthesis-render gives for the default preset with collision.enabled=true, bit for bit,
# and the recovery file is gone. Skipped (77) without Xvfb, xdotool or ImageMagick.
set -u
bin=$1
. "$(dirname "$0")/support/app_harness.sh"
[ "${2:-}" = "--inside" ] || run_in_xvfb app_recovery "" "$0" "$bin"

# ---- inside Xvfb ---------------------------------------------------------------------------
tmp=$3
state_dir=$XDG_STATE_HOME/anthesis
"$bin/anthesis" >"$tmp/app.log" 2>&1 &
pid=$!
wait_window
away
wait_flower 120
press k
file=$state_dir/recovery-$pid.json
for i in $(seq 1 40); do
    sleep 0.25
    [ -f "$file" ] && break
done
[ -f "$file" ] || fail "no recovery file $file after an unsaved edit"
grep -q '"kind": "preset"' "$file" || fail "the recovery file names no preset: $(head -c 300 "$file")"
xdotool search --name '^Anthesis - \*' >/dev/null 2>&1 || fail "the title does not mark the unsaved edit"
kill -9 "$pid"
wait "$pid" 2>/dev/null
[ -f "$file" ] || fail "the recovery file went with the killed app"

# The next start: offered, restored (--restore: as the dialog's Restore), the same state.
restored=$("$bin/anthesis" --restore --print-hash 30 2>"$tmp/restore.err") ||
    fail "the restored start failed: $(cat "$tmp/restore.err")"
expected=$("$bin/anthesis-render" --set collision.enabled=true --frame 30 --hash) ||
    fail "anthesis-render --hash failed"
grep -q "did not end cleanly" "$tmp/restore.err" ||
    fail "the next start did not say it found unsaved edits: $(cat "$tmp/restore.err")"
echo "app_recovery: restored '$restored', anthesis-render '$expected'"
[ "$restored" = "$expected" ] || fail "the restored flower is not the edited one"
[ -f "$file" ] && fail "the recovery file is still there after it was restored"
echo "app_recovery: passed"
exit 0
