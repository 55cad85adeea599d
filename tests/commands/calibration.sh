#!/usr/bin/env bash
# Calibration and HIL end to end with the robot program of one build (the
# host's, or the ARM build under qemu-arm): timing samples fitted into a
# profile that loads; HIL runs on loopback whose outputs equal the desktop
# interpreter's bit for bit; telemetry replayed beside the twin; bad input
# refused with its place named.
# usage: calibration.sh KOREVO ROBOT EMULATOR TELEMETRY_TOOL SOURCE_DIR WORK_DIR
set -euo pipefail
korevo=$1 robot=$2 emulator=$3 telemetry_tool=$4 src=$5 work=$6
rm -rf "$work" && mkdir -p "$work"
config="$src/configs/korebot.toml"

# Timing: quick samples (the times here say nothing of the robot), fitted.
# shellcheck disable=SC2086
$emulator "$robot" calibrate --quick --no-motors --config "$config" --out "$work/timing.samples" 2> "$work/calibrate.txt"
head -1 "$work/timing.samples" | grep -qx "korevo-timing-samples 1"
# An output that cannot be written is refused before the work, not after it.
# shellcheck disable=SC2086
if $emulator "$robot" calibrate --quick --no-motors --config "$config" --out "$work" 2> "$work/out-dir.txt"; then
  echo "calibrate accepted a folder as its output"; exit 1
fi
grep -q "is a folder; name a file in it" "$work/out-dir.txt" || { cat "$work/out-dir.txt"; exit 1; }
[ "$(grep -c "^sample	program" "$work/timing.samples")" -ge 100 ] || { echo "too few program samples"; exit 1; }
"$korevo" fit-profile "$work/timing.samples" --config "$config" --out "$work/measured.toml" > "$work/fit.txt"
grep -q '^kind = "measured"' "$work/measured.toml"
# Every cost entry (54: WRITE, READ, LASTOMEGA, LASTV and the five wide ones of MEDIAN and STDV included), READ
# free like the other leaves.
[ "$(grep -c '^"' "$work/measured.toml")" -eq 54 ] || { echo "the profile does not have 54 entries"; exit 1; }
grep -q '^"STDV.7.wide" = ' "$work/measured.toml" || { echo "no STDV.7.wide"; exit 1; }
grep -q '^"READ" = { base = 0, per_pixel = 0 }' "$work/measured.toml" || { echo "READ is not free"; exit 1; }
grep -q "^| MEDIAN.7 | " "$work/fit.txt"
# The measured profile is used as any other.
"$korevo" eval "$src/examples/steer-to-dark.kvp" --image "$src/examples/line.pgm" --config "$config" \
  --profile "$work/measured.toml" > /dev/null
"$korevo" simulate "$src/examples/go-straight.kvp" --runs 1 --seconds 1 --config "$config" \
  --profile "$work/measured.toml" --out "$work/sim" | grep -q "profile $work/measured.toml"
# Moving the robot is never combined with the options of the timing run.
# shellcheck disable=SC2086
if $emulator "$robot" calibrate --motors --no-motors --out "$work/m.samples" 2> "$work/motors.txt"; then exit 1; fi
grep -q "does not go with" "$work/motors.txt"
# A damaged samples file is refused with its line.
sed '12s/\t[0-9]*\t/\tlots\t/' "$work/timing.samples" > "$work/bad.samples"
if "$korevo" fit-profile "$work/bad.samples" --config "$config" --out "$work/bad.toml" 2> "$work/bad.txt"; then
  echo "a damaged samples file was fitted"; exit 1
fi
grep -q "bad.samples:12: sample:" "$work/bad.txt" || { cat "$work/bad.txt"; exit 1; }
[ ! -e "$work/bad.toml" ] || { echo "a profile was written from bad samples"; exit 1; }

# HIL: the robot program serves three sessions on loopback.
# shellcheck disable=SC2086
$emulator "$robot" hil --listen 127.0.0.1:0 --sessions 3 --config "$config" > "$work/robot.txt" 2> "$work/robot-log.txt" &
server=$!
trap 'kill $server 2> /dev/null || true' EXIT
for _ in $(seq 100); do grep -q "listening on" "$work/robot.txt" 2> /dev/null && break; sleep 0.1; done
port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/robot.txt")
[ -n "$port" ] || { echo "the robot program did not listen"; cat "$work/robot-log.txt"; exit 1; }
k=0
for program in "$src/examples/reference-line-follower.kvp" "$src/tests/commands/programs/p1.kvp" \
               "$src/tests/commands/programs/p3.kvp"; do
  k=$((k + 1))
  "$korevo" hil --robot "127.0.0.1:$port" "$program" --seconds 3 --seed "$k" --config "$config" \
    --out "$work/hil-$k" --fit-profile "$work/hil-$k.toml" > "$work/hil-$k.txt"
  frames=$(sed -n 's/^frames \([0-9]*\),.*/\1/p' "$work/hil-$k.txt")
  [ "$frames" -ge 60 ] || { echo "only $frames frames"; exit 1; }
  grep -q "^outputs: $frames of $frames bit-identical" "$work/hil-$k.txt" || { cat "$work/hil-$k.txt"; exit 1; }
  [ "$(wc -l < "$work/hil-$k/hil.csv")" -eq $((frames + 1)) ]
  grep -q '^kind = "measured"' "$work/hil-$k.toml"
done
wait $server
trap - EXIT
[ "$(grep -c "ended by Bye" "$work/robot-log.txt")" -eq 3 ] || { cat "$work/robot-log.txt"; exit 1; }
# The robot listens only where it is told, and refuses what is not an address.
# shellcheck disable=SC2086
if $emulator "$robot" hil --listen robot.local:7070 --config "$config" 2> "$work/addr.txt"; then exit 1; fi
grep -q "not a numeric IPv4 address" "$work/addr.txt"
# shellcheck disable=SC2086
if $emulator "$robot" hil --listen 0.0.0.0:7070 --config "$config" 2> "$work/addr.txt"; then exit 1; fi
grep -q "would listen on every interface" "$work/addr.txt"
# The program's --help lists each command's own usage lines.
# shellcheck disable=SC2086
$emulator "$robot" --help > "$work/help.txt"
for line in "korevo-robot hil --listen ADDRESS:PORT" "\[--frame-budget-ms MS\]" "korevo-robot calibrate --motors --out" \
            "korevo-robot eval --list PROGRAMS"; do
  grep -q "$line" "$work/help.txt" || { echo "--help lacks: $line"; cat "$work/help.txt"; exit 1; }
done
# Each command takes its own options: another command's is refused by name.
# shellcheck disable=SC2086
if $emulator "$robot" run "$src/examples/go-straight.kvp" --listen 127.0.0.1:1 --quick --config "$config" \
     2> "$work/options.txt"; then
  echo "run took hil's and calibrate's options"; exit 1
fi
grep -q "run: --listen is not an option of run" "$work/options.txt" || { cat "$work/options.txt"; exit 1; }

# With a shared key (this build's libsodium): a keyed run is whole and
# bit-identical; a desktop without the key is refused before any frame.
od -An -N32 -tx1 /dev/urandom | tr -d ' \n' > "$work/hil.key"
chmod 600 "$work/hil.key"
# shellcheck disable=SC2086
$emulator "$robot" hil --listen 127.0.0.1:0 --sessions 2 --key "$work/hil.key" --config "$config" \
  > "$work/robot-key.txt" 2> "$work/robot-key-log.txt" &
server=$!
trap 'kill $server 2> /dev/null || true' EXIT
for _ in $(seq 100); do grep -q "listening on" "$work/robot-key.txt" 2> /dev/null && break; sleep 0.1; done
port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/robot-key.txt")
[ -n "$port" ] || { echo "the keyed robot program did not listen"; cat "$work/robot-key-log.txt"; exit 1; }
if "$korevo" hil --robot "127.0.0.1:$port" "$src/tests/commands/programs/p1.kvp" --seconds 1 --config "$config" \
     --out "$work/hil-nokey" > /dev/null 2> "$work/nokey.txt"; then
  echo "a desktop without the key was served"; exit 1
fi
grep -q "requires the shared key" "$work/nokey.txt" || { cat "$work/nokey.txt"; exit 1; }
"$korevo" hil --robot "127.0.0.1:$port" "$src/tests/commands/programs/p1.kvp" --seconds 2 --config "$config" \
  --key "$work/hil.key" --out "$work/hil-key" > "$work/hil-key.txt"
frames=$(sed -n 's/^frames \([0-9]*\),.*/\1/p' "$work/hil-key.txt")
grep -q "^outputs: $frames of $frames bit-identical" "$work/hil-key.txt" || { cat "$work/hil-key.txt"; exit 1; }
# A refused session (no key) into the same folder says why and leaves the
# last good session's table as it was; refused clients take no session.
cp "$work/hil-key/hil.csv" "$work/hil-key.csv"
if "$korevo" hil --robot "127.0.0.1:$port" "$src/tests/commands/programs/p1.kvp" --seconds 1 --config "$config" \
     --out "$work/hil-key" > "$work/refused.txt" 2>&1; then
  echo "a desktop without the key was served"; exit 1
fi
grep -q "no frame ran (.*requires the shared key.*); .*hil-key/hil.csv is left as it was" "$work/refused.txt" ||
  { cat "$work/refused.txt"; exit 1; }
if grep -q "bit-identical\|mean absolute error" "$work/refused.txt"; then cat "$work/refused.txt"; exit 1; fi
cmp "$work/hil-key/hil.csv" "$work/hil-key.csv"
"$korevo" hil --robot "127.0.0.1:$port" "$src/tests/commands/programs/p1.kvp" --seconds 1 --config "$config" \
  --key "$work/hil.key" --out "$work/hil-key2" > "$work/hil-key2.txt"
wait $server
trap - EXIT
grep -q "session 2: .*ended by Bye" "$work/robot-key-log.txt" || { cat "$work/robot-key-log.txt"; exit 1; }

# Camera: "captured" frames (here the OSMesa camera's views of a world of
# another seed, from poses that mostly miss its line) set beside the planar
# camera's views along its line. This checks the chain (statistics,
# suggestions, the world file written), not the fit's accuracy: with these
# frames the line's gray is suggested far from the twin's (about 145 for
# 20), because the frames hardly show the line.
mkdir -p "$work/frames"
k=0
for pose in 0,-1.3,20 0.5,0,90 -1,0.5,0 1,1,200; do
  k=$((k + 1))
  "$korevo" render --seed 4 --camera osmesa --background black --pose "$pose" --config "$config" \
    --out "$work/frames/frame-00$k.pgm" > /dev/null
done
"$korevo" compare-frames "$work/frames" --frames 8 --config "$config" --world "$src/configs/worlds/search.toml" \
  --out "$work/compare" --write-world "$work/fitted-world.toml" > "$work/compare.txt"
grep -q "^  floor.gray = " "$work/compare.txt" || { cat "$work/compare.txt"; exit 1; }
grep -q "^floor gray (median)" "$work/compare.txt"
# The fitted world file: search.toml's lines and comments, the fitted keys
# replaced (the suggestion printed is the value written), and it loads.
floor=$(sed -n 's/^  floor.gray = \([0-9]*\) .*/\1/p' "$work/compare.txt")
grep -q "^gray = $floor  # fitted by korevo compare-frames from $work/frames; was: 200" "$work/fitted-world.toml" \
  || { cat "$work/fitted-world.toml"; exit 1; }
grep -q '^scenario = "search"' "$work/fitted-world.toml"
grep -q '"a 5m x 5m clear gray plane surface"' "$work/fitted-world.toml"
grep -q "^wrote $work/fitted-world.toml (world " "$work/compare.txt"
"$korevo" render --world "$work/fitted-world.toml" --pose 0,0,0 --config "$config" --out "$work/fitted.png" > /dev/null
[ -s "$work/compare/side-by-side.png" ]
if "$korevo" compare-frames "$work/sim" --config "$config" 2> "$work/noframes.txt"; then exit 1; fi
grep -q "no .pgm frames" "$work/noframes.txt"

# Replay: a circle driven by a synthetic robot, beside the twin.
"$telemetry_tool" "$work/circle.bin" 20000 0.105
"$korevo" replay "$work/circle.bin" --program "$src/examples/go-straight.kvp" --config "$config" \
  --out "$work/replay" > "$work/replay.txt"
[ "$(wc -l < "$work/replay/robot.csv")" -eq 301 ]
[ -s "$work/replay/twin.csv" ] && [ -s "$work/replay/replay.png" ]
# 299 steps of 1/30 s at 1 rad/s: the odometry's heading turned 9.97 rad from the start.
awk -F, 'NR == 2 { first = $4 } END { d = $4 - first - 299 / 30; if (d < -0.02 || d > 0.02) { print "turned " $4 - first; exit 1 } }' \
  "$work/replay/robot.csv"
grep -q "the commands part at" "$work/replay.txt"
# The twin's last outputs (what LASTOMEGA and LASTV read next) are go-straight's
# own V and omega, within the limits and so the commands.
head -1 "$work/replay/twin.csv" | grep -q ',last_omega,last_v$'
awk -F, 'NR > 1 && ($13 != $5 || $14 != $6 || $14 == 0) { print "row " NR ": " $0; bad = 1 } END { exit bad }' \
  "$work/replay/twin.csv"
echo "calibration: profile fitted, 3 HIL runs bit-identical, replay written"
