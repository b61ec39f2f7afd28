#!/usr/bin/env bash
# `cb3a bench rti` of this checkout beside the same benchmark built from another commit
# (default: the commit before the server limits were merged), run alternately in one go,
# with the ratio of each figure. The other commit is exported into a temporary folder and
# built there (its own target folder, kept between runs under /tmp to save rebuilding).
#
#   scripts/bench-rti-against.sh [--rev REV] [--rounds N] [--ours BIN] [-- BENCH ARGS...]
#
# --ours: a cb3a binary to stand for this checkout (default: its release build).
#
# Best of N rounds per binary (a loaded machine only ever slows a run down); the load
# average is printed beside the figures.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
REV=b3c010b5c77a2ff41c7d35e6263eed525bd26c62 # first parent of "merge limits" (b3c8c59)
ROUNDS=3
OURS=
while [ $# -gt 0 ]; do
  case $1 in
    --rev) REV=$2; shift 2 ;;
    --rounds) ROUNDS=$2; shift 2 ;;
    --ours) OURS=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "usage: $0 [--rev REV] [--rounds N] [--ours BIN] [-- BENCH ARGS...]" >&2; exit 2 ;;
  esac
done
rev=$(git -C "$here" rev-parse --short "$REV")
src=/tmp/cb3a-bench-$rev
if [ ! -x "$src/target/release/cb3a" ]; then
  rm -rf "$src/tree" && mkdir -p "$src/tree"
  git -C "$here" archive "$REV" | tar -x -C "$src/tree"
  (cd "$src/tree" && CARGO_TARGET_DIR="$src/target" cargo build --release --bin cb3a >&2)
fi
if [ -z "$OURS" ]; then
  (cd "$here" && cargo build --release --bin cb3a >&2)
  OURS=$here/target/release/cb3a
fi
ours=$OURS
theirs=$src/target/release/cb3a
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$ROUNDS"); do
  # A failed round is reported and left out of the best-of.
  "$ours" bench rti "$@" >"$out/ours.$i" 2>"$out/err" || { echo "round $i (ours) failed: $(tail -1 "$out/err")" >&2; : >"$out/ours.$i"; }
  "$theirs" bench rti "$@" >"$out/theirs.$i" 2>"$out/err" || { echo "round $i (before) failed: $(tail -1 "$out/err")" >&2; : >"$out/theirs.$i"; }
done
echo "cb3a bench rti $*: $ours against $rev, best of $ROUNDS each, alternately"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
# Throughput lines: "<driver> <size> B ... = <n> /s"; round trips: "<driver> median <us> us".
awk '
  FNR == 1 { who = (FILENAME ~ /ours/) ? "ours" : "theirs" }
  /messages in/ { for (i = 1; i <= NF; i++) if ($(i + 1) == "/s") { k = ""; for (j = 1; $j != "B" && j < NF; j++) k = k $j " "; k = k "B /s"; v = $i; if (v > best[who, k]) best[who, k] = v; keys[k] = 1; up[k] = 1 } }
  / median / && $1 !~ /raw/ { k = $1 " round trip us"; v = $3; if (!((who, k) in best) || v < best[who, k]) best[who, k] = v; keys[k] = 1 }
  END {
    for (k in keys) if ((("ours", k) in best) && (("theirs", k) in best)) {
      o = best["ours", k]; t = best["theirs", k]
      r = (k in up) ? o / t : t / o
      printf "  %-26s ours %12.1f  before %12.1f  speed ratio (ours/before) %.3f\n", k, o, t, r
    }
  }' "$out"/ours.* "$out"/theirs.* | sort
