#!/usr/bin/env bash
# README command (1): install what is missing, build, and run the main job on the
# embedded default world: start cave-server, fetch the region around the spawn point
# with the reference client (every chunk's hash checked, the region welded and
# validated), and write its mesh and picture to out/. It also generates the thesis's
# single cave model offline (out/cave.*), the picture the README shows. The server
# also serves the browser viewer (client/web) on its HTTP listener: the script prints
# its URL; with --serve it keeps the server up for it until Ctrl-C.
set -euo pipefail
serve=0
[ "${1:-}" = "--serve" ] && serve=1
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
bin=build/release/bin
mkdir -p out

echo "=== the thesis model (chapters 3-5), offline"
"$bin/cave-client" model --stalactites --out out/cave.ply --stats out/cave.json --png out/cave.png

echo "=== cave-server on the default world"
"$bin/cave-server" --host 127.0.0.1 --port 0 --http-port 0 > out/server.out 2> out/server.log &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
port=""
for _ in $(seq 1 300); do  # up to 30 s for the world to load
  port=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\)$/\1/p' out/server.out)
  http=$(sed -n 's/^http on 127\.0\.0\.1:\([0-9]*\)$/\1/p' out/server.out)
  [ -n "$port" ] && [ -n "$http" ] && break
  kill -0 "$server" 2>/dev/null || { cat out/server.log; echo "cave-server exited" >&2; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { echo "cave-server did not start listening" >&2; exit 1; }
echo "listening on 127.0.0.1:$port"
echo "viewer: http://127.0.0.1:$http/ (the browser viewer, streamed from this server)"

echo "=== fetch the region around spawn"
read -r sx sy sz < <("$bin/cave-client" info | python3 -c \
  'import json, sys; s = json.load(sys.stdin)["spawn"]; print(*s)')
box=$(python3 -c "print($sx - 32, $sy - 16, $sz - 32, $sx + 32, $sy + 14, $sz + 32)")
# shellcheck disable=SC2086
"$bin/cave-client" fetch --server "127.0.0.1:$port" --box $box \
  --out out/region.ply --png out/region.png --stats out/region.json

if [ "$serve" = 1 ]; then
  echo "=== serving the viewer at http://127.0.0.1:$http/ until Ctrl-C"
  trap 'kill -TERM "$server" 2>/dev/null || true' INT TERM
  wait "$server" || true
else
  kill -TERM "$server"
  wait "$server"
fi
trap - EXIT
echo "=== server statistics"
grep '^stats ' out/server.out || true
echo "wrote out/cave.{ply,json,png} and out/region.{ply,json,png}"
