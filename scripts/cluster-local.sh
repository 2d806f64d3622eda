#!/usr/bin/env bash
# The cluster of docker/ (replicas of cave-server behind HAProxy) on loopback, with real
# processes, for machines without a container engine and for the cluster tests.
#
#   scripts/cluster-local.sh [--replicas N] [--port P] [--world default|FILE]
#                            [--cache-mb M] [--threads T] [--server-bin PATH]
#                            [--client-bin PATH] [--workdir DIR] [--prometheus]
#
# Starts N (3) cave-server replicas on free 127.0.0.1 ports (--port 0, learning each
# port from its `listening on` line), writes an HAProxy configuration derived from
# docker/haproxy.cfg that balances 127.0.0.1:P (P = 0: a free port) across them, starts
# Debian's haproxy in the foreground under this script, waits until `cave-client
# health` answers through the balancer, and prints, one per line:
#   replica I pid PID on 127.0.0.1:PORT     (for each replica, I = 1..N; with
#                                            --prometheus followed by
#                                            ` http 127.0.0.1:HTTP_PORT`)
#   haproxy pid PID config FILE
#   prometheus pid PID on 127.0.0.1:PORT    (only with --prometheus)
#   balancer on 127.0.0.1:PORT              (last: the cluster is ready)
# With --prometheus the replicas also run their HTTP listener (--http-port 0) and
# Debian's prometheus scrapes every replica's /metrics each second (job "cave", a
# data directory in the work directory) on a free 127.0.0.1 port; it stops with the
# cluster.
# Then it supervises: a replica that exits (killed by a test, say) is reported as
#   replica I exited CODE                   (and `replica I stats {JSON}` if it drained)
# and the others carry on. On SIGTERM or SIGINT (Ctrl-C in the foreground; a shell's
# background jobs ignore SIGINT, so send those SIGTERM) it stops everything: SIGTERM to
# each live replica so that it drains (SIGKILL after 15 s), the same two lines for each,
# then haproxy (soft stop). Exit status: 0 if every live replica drained and exited 0,
# 1 for a failure to start, a replica that did not drain, or haproxy dying, 2 for bad
# arguments.
#
# Logs and configuration go to --workdir (default: a new temporary directory, removed
# at exit). Only 127.0.0.1 is used; every wait is bounded.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
replicas=3
port=0
world=default
cache_mb=64
threads=1
server_bin="$root/build/release/bin/cave-server"
client_bin=""  # default: next to the server
workdir=""
prometheus=0

usage() {
  sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"
}
die_usage() {
  echo "cluster-local: $1 (see --help)" >&2
  exit 2
}
is_uint() { [[ "$1" =~ ^[0-9]+$ ]]; }

while [ $# -gt 0 ]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --prometheus) prometheus=1; shift ;;
    --replicas | --port | --world | --cache-mb | --threads | --server-bin | --client-bin | --workdir)
      [ $# -ge 2 ] || die_usage "$1 needs a value"
      case "$1" in
        --replicas) replicas="$2" ;;
        --port) port="$2" ;;
        --world) world="$2" ;;
        --cache-mb) cache_mb="$2" ;;
        --threads) threads="$2" ;;
        --server-bin) server_bin="$2" ;;
        --client-bin) client_bin="$2" ;;
        --workdir) workdir="$2" ;;
      esac
      shift 2 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
done
# 16 replicas is far more than a 2-core machine can use; the bound keeps a typo from
# starting hundreds of servers.
{ is_uint "$replicas" && [ "$replicas" -ge 1 ] && [ "$replicas" -le 16 ]; } ||
  die_usage "--replicas must be 1..16"
{ is_uint "$port" && [ "$port" -le 65535 ]; } || die_usage "--port must be 0..65535"
{ is_uint "$cache_mb" && [ "$cache_mb" -ge 1 ]; } || die_usage "--cache-mb must be a positive integer"
{ is_uint "$threads" && [ "$threads" -le 64 ]; } || die_usage "--threads must be 0..64"
[ -x "$server_bin" ] || die_usage "no cave-server at $server_bin (build first, or --server-bin)"
command -v haproxy >/dev/null || die_usage "haproxy is not installed (scripts/install-deps.sh)"
[ "$prometheus" -eq 0 ] || command -v prometheus >/dev/null ||
  die_usage "prometheus is not installed (scripts/install-deps.sh)"
[ -n "$client_bin" ] || client_bin="$(dirname "$server_bin")/cave-client"
# `cave-client health` is the readiness check through the balancer.
[ -x "$client_bin" ] || die_usage "no cave-client at $client_bin (--client-bin)"
template="$root/docker/haproxy.cfg"

own_workdir=0
if [ -z "$workdir" ]; then
  workdir="$(mktemp -d "${TMPDIR:-/tmp}/cave-cluster.XXXXXX")" || exit 1
  own_workdir=1
else
  mkdir -p "$workdir" || exit 1
fi

declare -a pids=() ports=() http_ports=()  # index 1..N; pids[i] empty once replica i is gone
haproxy_pid=""
prometheus_pid=""
stopping=0
trap 'stopping=1' INT TERM
# However this script ends (even by a bug), leave no process behind.
trap 'kill_all' EXIT
# A reader that went away (a test that died) must not kill us before the cleanup.
trap '' PIPE

# True once PID has exited (a zombie waiting for `wait`, or gone).
exited() {
  local state
  state="$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null)" || return 0
  [ -z "$state" ] || [ "$state" = Z ]
}

# Waits until PID exits, at most $2 tenths of a second; false on timeout.
wait_exit() {
  local pid="$1" tenths="$2" n=0
  while ! exited "$pid"; do
    [ "$n" -lt "$tenths" ] || return 1
    sleep 0.1
    n=$((n + 1))
  done
}

# Reports that replica I exited with code RC (and its drain statistics, if it printed
# them) and forgets its pid; true only for code 0.
report_replica() {
  local i="$1" rc="$2" stats
  pids[i]=""
  echo "replica $i exited $rc"
  stats="$(grep -m1 '^stats ' "$workdir/replica-$i.out" 2>/dev/null)" &&
    echo "replica $i ${stats}"
  [ "$rc" -eq 0 ]
}

# Stops every live replica (SIGTERM: drain), then haproxy; false if anything was not
# clean.
stop_all() {
  local i clean=0
  for i in $(seq 1 "$replicas"); do
    [ -n "${pids[$i]:-}" ] && kill -TERM "${pids[$i]}" 2>/dev/null
  done
  for i in $(seq 1 "$replicas"); do
    [ -n "${pids[$i]:-}" ] || continue
    # The server drains for at most drain_timeout_ms (3 s) plus close_timeout_ms (2 s);
    # 15 s is for a loaded machine.
    if ! wait_exit "${pids[$i]}" 150; then
      echo "replica $i did not stop within 15 s; killing it" >&2
      kill -KILL "${pids[$i]}" 2>/dev/null
      wait_exit "${pids[$i]}" 50
    fi
    wait "${pids[$i]}"
    report_replica "$i" "$?" || clean=1
  done
  if [ -n "$prometheus_pid" ]; then
    kill -TERM "$prometheus_pid" 2>/dev/null
    if ! wait_exit "$prometheus_pid" 100; then
      kill -KILL "$prometheus_pid" 2>/dev/null
      wait_exit "$prometheus_pid" 50
    fi
    wait "$prometheus_pid" 2>/dev/null
    prometheus_pid=""
  fi
  if [ -n "$haproxy_pid" ]; then
    # Soft stop: no sessions are left once the replicas are gone, so it exits at once.
    kill -USR1 "$haproxy_pid" 2>/dev/null
    if ! wait_exit "$haproxy_pid" 50; then
      kill -KILL "$haproxy_pid" 2>/dev/null
      wait_exit "$haproxy_pid" 50
      clean=1
    fi
    wait "$haproxy_pid" 2>/dev/null
    haproxy_pid=""
  fi
  [ "$own_workdir" -eq 1 ] && rm -rf "$workdir"
  return "$clean"
}

# SIGKILL to whatever is still running (normally nothing: stop_all reaps everything).
# shellcheck disable=SC2317  # called from the EXIT trap
kill_all() {
  local pid
  for pid in "${pids[@]}" "$haproxy_pid" "$prometheus_pid"; do
    [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null
  done
}

fail_start() {
  echo "cluster-local: $1" >&2
  stop_all >/dev/null
  exit 1
}

# A free 127.0.0.1 port (the kernel's pick; haproxy binds it a moment later, and a start
# that loses the race is retried with another).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

http_flags=()
[ "$prometheus" -eq 1 ] && http_flags=(--http-port 0)
for i in $(seq 1 "$replicas"); do
  "$server_bin" --host 127.0.0.1 --port 0 --world "$world" --cache-mb "$cache_mb" \
    --threads "$threads" "${http_flags[@]}" >"$workdir/replica-$i.out" 2>"$workdir/replica-$i.log" &
  pids[i]=$!
done
for i in $(seq 1 "$replicas"); do
  # Building the world takes well under a second; 15 s is for a loaded machine. The
  # `http on` line (with --prometheus) follows the `listening on` line.
  line="" http_line=""
  for _ in $(seq 1 150); do
    line="$(grep -m1 '^listening on 127\.0\.0\.1:' "$workdir/replica-$i.out")"
    [ "$prometheus" -eq 1 ] && http_line="$(grep -m1 '^http on 127\.0\.0\.1:' "$workdir/replica-$i.out")"
    [ -n "$line" ] && { [ "$prometheus" -eq 0 ] || [ -n "$http_line" ]; } && break
    line=""
    exited "${pids[$i]}" && break
    [ "$stopping" -eq 0 ] || fail_start "interrupted while starting"
    sleep 0.1
  done
  [ -n "$line" ] || fail_start "replica $i did not start; its log:
$(tail -n 20 "$workdir/replica-$i.log")"
  ports[i]="${line##*:}"
  http_ports[i]="${http_line##*:}"
done

# The configuration: docker/haproxy.cfg with this bind address and these servers, and
# without the Docker DNS resolvers (the section at its end).
write_config() {
  local servers="" i
  for i in $(seq 1 "$replicas"); do
    servers+="    server replica-$i 127.0.0.1:${ports[$i]}"$'\n'
  done
  awk -v bind="127.0.0.1:$1" -v servers="$servers" '
    /^resolvers / { exit }
    /^[ \t]*bind / { sub(/bind .*/, "bind " bind); binds++ }
    /^[ \t]*server-template / { printf "%s", servers; templates++; next }
    { print }
    END { if (binds != 1 || templates != 1) exit 1 }
  ' "$template" >"$workdir/haproxy.cfg"
}

attempts=1
[ "$port" -eq 0 ] && attempts=3
ready=0
for _ in $(seq 1 "$attempts"); do
  bal_port="$port"
  [ "$port" -eq 0 ] && bal_port="$(free_port)"
  write_config "$bal_port" ||
    fail_start "$template no longer has exactly one 'bind' and one 'server-template' line"
  check="$(haproxy -c -f "$workdir/haproxy.cfg" 2>&1)" || fail_start "bad haproxy config: $check"
  haproxy -db -f "$workdir/haproxy.cfg" >"$workdir/haproxy.log" 2>&1 &
  haproxy_pid=$!
  # Ready when the protocol's health answer comes back through the balancer.
  for _ in $(seq 1 50); do
    [ "$stopping" -eq 0 ] || fail_start "interrupted while starting"
    if "$client_bin" health --server "127.0.0.1:$bal_port" --timeout-ms 1000 >/dev/null 2>&1; then
      ready=1
      break
    fi
    exited "$haproxy_pid" && break
    sleep 0.1
  done
  [ "$ready" -eq 1 ] && break
  if exited "$haproxy_pid"; then
    wait "$haproxy_pid" 2>/dev/null
  else
    kill -KILL "$haproxy_pid" 2>/dev/null
    wait "$haproxy_pid" 2>/dev/null
  fi
  haproxy_pid=""
done
[ "$ready" -eq 1 ] || fail_start "the balancer did not answer; haproxy's log:
$(tail -n 20 "$workdir/haproxy.log" 2>/dev/null)"

# Prometheus scraping every replica's HTTP listener each second.
start_prometheus() {
  local targets="" i prom_port _
  for i in $(seq 1 "$replicas"); do
    targets+="'127.0.0.1:${http_ports[$i]}', "
  done
  cat >"$workdir/prometheus.yml" <<EOF_PROM
global:
  scrape_interval: 1s
  scrape_timeout: 1s
scrape_configs:
  - job_name: cave
    static_configs:
      - targets: [${targets%, }]
EOF_PROM
  mkdir -p "$workdir/prometheus-data"
  for _ in 1 2 3; do
    prom_port="$(free_port)"
    prometheus --config.file="$workdir/prometheus.yml" \
      --storage.tsdb.path="$workdir/prometheus-data" \
      --web.listen-address="127.0.0.1:$prom_port" >"$workdir/prometheus.log" 2>&1 &
    prometheus_pid=$!
    # Ready within about a second; 30 s is for a loaded machine.
    for _ in $(seq 1 300); do
      [ "$stopping" -eq 0 ] || fail_start "interrupted while starting"
      if python3 -c 'import sys, urllib.request; urllib.request.urlopen(sys.argv[1], timeout=1)' \
        "http://127.0.0.1:$prom_port/-/ready" 2>/dev/null; then
        prometheus_port="$prom_port"
        return 0
      fi
      exited "$prometheus_pid" && break
      sleep 0.1
    done
    kill -KILL "$prometheus_pid" 2>/dev/null
    wait "$prometheus_pid" 2>/dev/null
    prometheus_pid=""
  done
  return 1
}
if [ "$prometheus" -eq 1 ]; then
  start_prometheus || fail_start "prometheus did not start; its log:
$(tail -n 20 "$workdir/prometheus.log" 2>/dev/null)"
fi

for i in $(seq 1 "$replicas"); do
  if [ "$prometheus" -eq 1 ]; then
    echo "replica $i pid ${pids[$i]} on 127.0.0.1:${ports[$i]} http 127.0.0.1:${http_ports[$i]}"
  else
    echo "replica $i pid ${pids[$i]} on 127.0.0.1:${ports[$i]}"
  fi
done
echo "haproxy pid $haproxy_pid config $workdir/haproxy.cfg"
[ -n "$prometheus_pid" ] && echo "prometheus pid $prometheus_pid on 127.0.0.1:$prometheus_port"
echo "balancer on 127.0.0.1:$bal_port"

failed=0
while [ "$stopping" -eq 0 ]; do
  live=("$haproxy_pid")
  for i in $(seq 1 "$replicas"); do
    [ -n "${pids[$i]:-}" ] && live+=("${pids[$i]}")
  done
  # Returns when a child exits, or when a trapped signal arrives (done_pid then unset).
  wait -n -p done_pid "${live[@]}"
  rc=$?
  [ -n "${done_pid:-}" ] || continue
  if [ "$done_pid" = "$haproxy_pid" ]; then
    echo "haproxy exited $rc; its log: $workdir/haproxy.log" >&2
    haproxy_pid=""
    failed=1
    break
  fi
  for i in $(seq 1 "$replicas"); do
    # Already reaped by `wait -n`, which gave its code.
    [ "${pids[$i]:-}" = "$done_pid" ] && report_replica "$i" "$rc"
  done
done

stop_all || failed=1
exit "$failed"
