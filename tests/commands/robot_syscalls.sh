#!/usr/bin/env bash
# The system calls korevo-robot makes, seen by qemu-arm -strace in selftest,
# calibrate (timing, no motors), a HIL session and run (up to its camera:
# no camera here), against the table of docs/robot.md ("Which robots can run
# the binary"), which says the kernel each needs: a call the table does not
# list fails the test, so that a newer system call cannot creep in unseen.
# usage: robot_syscalls.sh KOREVO ROBOT QEMU SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 robot=$2 qemu=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
cd "$src"
trace() {  # NAME COMMAND...: the robot program's calls into WORK/NAME.calls
  local name=$1
  shift
  "$qemu" -cpu pxa255 -strace "$robot" "$@" > "$work/$name.out" 2> "$work/$name.strace" || true
  grep -oE '^[0-9]+ [a-z_0-9]+\(' "$work/$name.strace" | sed -E 's/^[0-9]+ //; s/\($//' | sort -u > "$work/$name.calls"
  [ -s "$work/$name.calls" ] || { echo "no system calls seen in $name"; cat "$work/$name.out"; exit 1; }
}
trace selftest selftest
trace calibrate calibrate --quick --no-motors --out "$work/samples.txt"
[ -s "$work/samples.txt" ] || { echo "calibrate wrote no samples"; cat "$work/calibrate.out"; exit 1; }
trace run run examples/reference-line-follower.kvp --seconds 0.1 --telemetry "$work/telemetry.bin"
"$qemu" -cpu pxa255 -strace "$robot" hil --listen 127.0.0.1:0 --sessions 1 > "$work/hil.out" 2> "$work/hil.strace" &
server=$!
trap 'kill $server 2> /dev/null || true' EXIT
for _ in $(seq 100); do grep -q "listening on" "$work/hil.out" 2> /dev/null && break; sleep 0.1; done
port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/hil.out")
[ -n "$port" ] || { echo "the robot program did not listen"; exit 1; }
"$korevo" hil --robot "127.0.0.1:$port" examples/reference-line-follower.kvp --seconds 1 --out "$work/hil" > /dev/null
wait $server
trap - EXIT
grep -oE '^[0-9]+ [a-z_0-9]+\(' "$work/hil.strace" | sed -E 's/^[0-9]+ //; s/\($//' | sort -u > "$work/hil.calls"
grep -qx accept4 "$work/hil.calls" || { echo "the HIL session was not traced"; exit 1; }

# The table's first column: every `name` of each row.
sed -n '/^### Which robots can run the binary/,/^To check a robot/p' docs/robot.md | grep '^| `' |
  cut -d'|' -f2 | grep -oE '`[a-z_0-9]+`' | tr -d '`' | sort -u > "$work/documented.calls"
sort -u "$work"/{selftest,calibrate,run,hil}.calls > "$work/seen.calls"
unlisted=$(comm -23 "$work/seen.calls" "$work/documented.calls")
if [ -n "$unlisted" ]; then
  echo "system calls that docs/robot.md does not list (add each with the kernel it needs):"
  echo "$unlisted"
  exit 1
fi
echo "robot system calls: $(wc -l < "$work/seen.calls") seen, every one in docs/robot.md's table of $(wc -l < "$work/documented.calls")"
