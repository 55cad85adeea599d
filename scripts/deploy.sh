#!/usr/bin/env bash
# Cross-builds, strips and copies korevo-robot, the robot description, its
# cost profile and a program to a KoreBot over ssh/scp (the robot's WiFi),
# optionally with a start-up script. See docs/robot.md, section 'Deploying ("flashing") to the KoreBot'.
#
# usage: scripts/deploy.sh [options] DESTINATION
#   DESTINATION          user@robot:/path (ssh) or a local folder (--transport local)
#   --program FILE       program to install as programs/NAME.kvp (repeatable)
#   --config FILE        robot description (default configs/korebot.toml)
#   --build-dir DIR      the XScale build (default build/xscale)
#   --no-build           use the build as it is
#   --start-script       also install korevo-start.sh, which runs the first program at boot
#   --transport ssh|local  how to copy (default ssh)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build/xscale config=$here/configs/korebot.toml transport=ssh build_first=1 start_script=0
programs=() dest=""
while [ $# -gt 0 ]; do
  case $1 in
    --program) programs+=("$2"); shift 2 ;;
    --config) config=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --no-build) build_first=0; shift ;;
    --start-script) start_script=1; shift ;;
    --transport) transport=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "deploy: unknown option $1" >&2; exit 2 ;;
    *) dest=$1; shift ;;
  esac
done
[ -n "$dest" ] || { echo "deploy: give a DESTINATION (user@robot:/path, or a folder with --transport local)" >&2; exit 2; }
case $transport in ssh|local) ;; *) echo "deploy: --transport is ssh or local" >&2; exit 2 ;; esac

if [ "$build_first" = 1 ]; then
  (cd "$here" && cmake --preset xscale > /dev/null && cmake --build --preset xscale --target korevo-robot)
fi
binary=$build/firmware/korevo-robot
[ -x "$binary" ] || { echo "deploy: $binary is missing: build the xscale preset" >&2; exit 1; }
strip=$(grep -m1 '^CMAKE_STRIP:' "$build/CMakeCache.txt" | cut -d= -f2)
[ -n "$strip" ] || strip=arm-linux-gnueabi-strip

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage/configs" "$stage/profiles" "$stage/programs"
"$strip" -o "$stage/korevo-robot" "$binary"
cp "$config" "$stage/configs/korebot.toml"
profile=$(sed -n 's/^profile *= *"\(.*\)".*/\1/p' "$config" | head -1)
case $profile in /*) src_profile=$profile ;; *) src_profile=$here/$profile ;; esac
cp "$src_profile" "$stage/profiles/$(basename "$profile")"
# The description names its profile relative to the install folder.
sed -i "s|^profile *= *\".*\"|profile = \"profiles/$(basename "$profile")\"|" "$stage/configs/korebot.toml"
first=""
for p in "${programs[@]}"; do
  cp "$p" "$stage/programs/"
  [ -n "$first" ] || first=programs/$(basename "$p")
done
if [ "$start_script" = 1 ]; then
  [ -n "$first" ] || { echo "deploy: --start-script needs a --program" >&2; exit 2; }
  cat > "$stage/korevo-start.sh" <<SCRIPT
#!/bin/sh
# Started at boot: drive with $first until stopped; motors stop on SIGTERM.
cd "\$(dirname "\$0")" && exec ./korevo-robot run $first --telemetry korevo-telemetry.bin
SCRIPT
  chmod +x "$stage/korevo-start.sh"
fi
size=$(stat -c %s "$stage/korevo-robot")
echo "deploy: korevo-robot stripped to $size bytes; $(ls "$stage/programs" | wc -l) program(s)"

if [ "$transport" = local ]; then
  mkdir -p "$dest"
  cp -r "$stage"/. "$dest"/
else
  host=${dest%%:*} path=${dest#*:}
  ssh "$host" "mkdir -p '$path'"
  scp -r "$stage"/. "$host:$path/"
fi
echo "deploy: installed into $dest; on the robot: cd $([ "$transport" = local ] && echo "$dest" || echo "${dest#*:}") && ./korevo-robot selftest"
