#!/usr/bin/env bash
# Runs a scenario across network namespaces on one machine, as if on four hosts: the RTI
# in one namespace, the eight CB3A federates spread over three others, each namespace
# joined to the RTI's by a veth pair with its own address (10.213.N.0/24, inside the
# namespaces only). Compares the outcome, the landing point and the SBED's state log with
# the in-process run, prints the wall time, and removes everything it made. Needs root and
# iproute2.
#
#   scripts/netns-mission.sh [--cb3a BIN] [--scenario FILE] [--out DIR] [--timeout SECS]
#                            [--fault relay|latency|bandwidth|partition]
#
# --fault routes host 3's federates through scripts/netns-relay.py in the RTI's namespace:
# no fault (the relay's own cost), 20 ms each way, a 200 kB/s cap, or all of host 3's
# traffic held for 5 s from 10 s on. Time starts only once every member has joined (seen
# through the RTI's MOM) and achieved the `cb3a-ready` synchronization point after its
# declarations, so a slow host's federates no longer miss the first interactions
# (tests/processes.rs has the --fault latency start as a test).
# Exit status: 0 equal to the in-process run, 1 different or failed, 2 cannot run here.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
BIN="$here/../target/release/cb3a"
SCENARIO="$here/../federations/geosurv2/mission.toml"
OUT=""
TIMEOUT=300
FAULT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --cb3a) BIN=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --timeout) TIMEOUT=$2; shift 2 ;;
    --fault) FAULT=$2; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" = 0 ] || { echo "netns-mission: needs root (network namespaces)" >&2; exit 2; }
command -v ip >/dev/null || { echo "netns-mission: needs iproute2 (ip)" >&2; exit 2; }
[ -x "$BIN" ] || { echo "netns-mission: no cb3a binary at $BIN (cargo build --release)" >&2; exit 2; }
[ -n "$OUT" ] || OUT=$(mktemp -d)
mkdir -p "$OUT"

tag="cb3a$$"
rti_ns="${tag}r"
hosts=("${tag}a" "${tag}b" "${tag}c")
# Which host runs which federate.
declare -A placement=([gcs]=1 [sbed]=1 [planner]=1 [autopilot]=2 [recovery]=2 [gps]=2 [detector]=3 [aircraft]=3)
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  for ns in "$rti_ns" "${hosts[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
}
trap cleanup EXIT
trap 'exit 1' INT TERM

ip netns add "$rti_ns" || { echo "netns-mission: cannot create network namespaces here" >&2; exit 2; }
ip -n "$rti_ns" link set lo up
for i in 1 2 3; do
  ns=${hosts[$((i - 1))]}
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip link add "${tag}r$i" netns "$rti_ns" type veth peer name "${tag}h$i" netns "$ns"
  ip -n "$rti_ns" addr add "10.213.$i.1/24" dev "${tag}r$i"
  ip -n "$rti_ns" link set "${tag}r$i" up
  ip -n "$ns" addr add "10.213.$i.2/24" dev "${tag}h$i"
  ip -n "$ns" link set "${tag}h$i" up
done

# Beyond loopback the RTI requires a shared secret.
secret=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')
export CB3A_RTI_SECRET=$secret
ip netns exec "$rti_ns" "$BIN" rti --listen 0.0.0.0:8989 >"$OUT/rti.out" 2>"$OUT/rti.err" &
pids+=($!)
for _ in $(seq 100); do grep -q listening "$OUT/rti.out" 2>/dev/null && break; sleep 0.1; done
grep -q listening "$OUT/rti.out" || { echo "netns-mission: the RTI did not start" >&2; exit 1; }

port3=8989
case "$FAULT" in
  "") ;;
  relay) relay=() ;;
  latency) relay=(--latency 20) ;;
  bandwidth) relay=(--bandwidth 200000) ;;
  partition) relay=(--partition 10:5) ;;
  *) echo "unknown fault $FAULT" >&2; exit 2 ;;
esac
if [ -n "$FAULT" ]; then
  # ${relay[@]+...}: an empty array under set -u.
  ip netns exec "$rti_ns" python3 "$here/netns-relay.py" 10.213.3.1:8990 127.0.0.1:8989 ${relay[@]+"${relay[@]}"} \
    >"$OUT/relay.out" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do grep -q relaying "$OUT/relay.out" 2>/dev/null && break; sleep 0.1; done
  port3=8990
fi

start=$(date +%s.%N)
fed_pids=()
for name in gcs sbed planner autopilot recovery gps detector aircraft; do
  h=${placement[$name]}
  port=8989
  [ "$h" = 3 ] && port=$port3
  ip netns exec "${hosts[$((h - 1))]}" timeout "$TIMEOUT" "$BIN" federate "$name" --scenario "$SCENARIO" \
    --rti "tcp://10.213.$h.1:$port" >"$OUT/$name.out" 2>&1 &
  fed_pids+=($!)
done
failed=0
for p in "${fed_pids[@]}"; do wait "$p" || failed=1; done
end=$(date +%s.%N)
wall=$(awk "BEGIN { print $end - $start }")

"$BIN" run "$SCENARIO" >"$OUT/inprocess.out"
inproc_start=$(date +%s.%N)
"$BIN" run "$SCENARIO" -q >/dev/null 2>&1 || true
inproc_wall=$(awk "BEGIN { print $(date +%s.%N) - $inproc_start }")

status=0
landing() { grep -h "landed under the parachute" "$@" | head -1 | sed 's/^ *//'; }
[ "$failed" = 0 ] || { echo "netns-mission: a federate failed (outputs in $OUT)"; status=1; }
grep -q "outcome: completed" "$OUT/gcs.out" || { echo "netns-mission: no completed outcome"; status=1; }
if [ "$(landing "$OUT/aircraft.out")" != "$(landing "$OUT/inprocess.out")" ]; then
  echo "netns-mission: landing differs: $(landing "$OUT/aircraft.out") vs $(landing "$OUT/inprocess.out")"
  status=1
fi
# The SBED's state log: every line it printed, as in the in-process run.
grep -h '  sbed ' "$OUT/inprocess.out" >"$OUT/sbed.inprocess" || true
grep -h '  sbed ' "$OUT/sbed.out" >"$OUT/sbed.netns" || true
if ! diff -q "$OUT/sbed.inprocess" "$OUT/sbed.netns" >/dev/null; then
  echo "netns-mission: SBED state log differs (diff $OUT/sbed.inprocess $OUT/sbed.netns)"
  status=1
fi
echo "netns-mission: fault=${FAULT:-none} wall ${wall}s across namespaces, ${inproc_wall}s in one process;" \
  "$(wc -l <"$OUT/sbed.netns") SBED log lines; $([ $status = 0 ] && echo equal || echo DIFFERENT)"
exit $status
