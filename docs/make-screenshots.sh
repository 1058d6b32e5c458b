#!/bin/sh
# Re-make the README's pictures: the TUI's plan view (a real `whereto tui` in a detached
# tmux pane, captured with its colours and drawn cell by cell as HTML) and the SVG of a
# plan, both photographed by headless Chromium. Needs tmux, python3 and chromium; writes
# only docs/*.png, docs/plan-kitchen.svg and a temporary directory.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${WHERETO_BIN:-$here/../target/release/whereto}
tmp=$(mktemp -d)
trap 'tmux kill-session -t whereto-shot 2>/dev/null || true; rm -rf "$tmp"' EXIT
shoot() { # shoot IN.html|svg OUT.png WxH
  chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run \
    --user-data-dir="$tmp/chrome" --screenshot="$2" --window-size="$3" "file://$1" >/dev/null 2>&1
}
wait_for() { # wait_for TEXT
  i=0
  until tmux capture-pane -p -t whereto-shot | grep -q "$1"; do
    i=$((i + 1)); [ $i -lt 300 ] || { echo "timed out waiting for $1" >&2; exit 1; }
    sleep 0.1
  done
}
tmux new-session -d -s whereto-shot -x 120 -y 40 \
  "cd '$tmp' && TERM=xterm-256color '$bin' tui --user ann --scene kitchen --db '$tmp/w.db'"
wait_for "Statement 1 / 12"
for k in 3 5 3 3 5 3 5 3 2 3 2 5; do tmux send-keys -t whereto-shot "$k"; sleep 0.2; done
wait_for "What matters to ann"
tmux send-keys -t whereto-shot Enter
wait_for "Why the"
tmux send-keys -t whereto-shot Down Down
sleep 0.5
tmux capture-pane -e -p -t whereto-shot > "$tmp/plan.txt"
tmux send-keys -t whereto-shot v
sleep 0.5
tmux capture-pane -e -p -t whereto-shot > "$tmp/side.txt"
tmux send-keys -t whereto-shot q
python3 "$here/ansi2html.py" < "$tmp/plan.txt" > "$tmp/plan.html"
python3 "$here/ansi2html.py" < "$tmp/side.txt" > "$tmp/side.html"
shoot "$tmp/plan.html" "$here/tui-plan.png" 1220,820
shoot "$tmp/side.html" "$here/tui-side.png" 1220,820
"$bin" --db "$tmp/w.db" plan --scene kitchen --user ann --svg "$here/plan-kitchen.svg" >/dev/null
shoot "$here/plan-kitchen.svg" "$here/plan-kitchen.png" 1400,1100
echo "wrote $here/tui-plan.png, tui-side.png, plan-kitchen.svg, plan-kitchen.png"
