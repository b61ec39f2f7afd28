#!/usr/bin/env bash
# Runs every fuzz target of the repository (each */fuzz/fuzz_targets/*.rs: FOM parse, codec
# decode, generated decoders of a recursive type, RTI frames, IPC frames and unmarshalling,
# SCXML load, and any target added later) for SECONDS each, then prints executions and
# crashes per target. Exits 1 if any target crashed.
#
#   scripts/fuzz.sh [SECONDS] [--loops]        (default 600 s per target)
#
# With cargo-fuzz and a nightly toolchain it runs `cargo +nightly fuzz run` (libFuzzer,
# coverage-guided). Without them (or with --loops) it builds the same target files on stable
# as plain seeded loops: scripts/fuzz-loop stands in for libfuzzer-sys and feeds each body
# seeded mutations of sample inputs (no coverage feedback; same seed, same inputs). Crash
# inputs land in target/fuzz-loops/crashes (loops) or the target's fuzz/artifacts (libFuzzer).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
secs=600
mode=auto
for arg in "$@"; do
  case "$arg" in
    --loops) mode=loops ;;
    *[!0-9]* | '') echo "usage: scripts/fuzz.sh [SECONDS] [--loops]" >&2; exit 2 ;;
    *) secs=$arg ;;
  esac
done
if [ "$mode" = auto ]; then
  if cargo +nightly fuzz --version >/dev/null 2>&1; then mode=libfuzzer; else mode=loops; fi
fi

# Sample inputs per target: the repository's own files of the kind the target reads.
samples() {
  case "$1" in
    fom/parse_str) echo federations codegen/tests/corpus-compile/fom ;;
    federates/sbed/load_str) find federations -name '*.scxml' ;;
    *) ;;
  esac
}

fuzz_dirs=$(find . -path ./target -prune -o -type d -name fuzz_targets -print | sed 's|^\./||; s|/fuzz/fuzz_targets$||' | sort)
echo "fuzz.sh: $mode, $secs s per target"
summary=()
failed=0
for crate in $fuzz_dirs; do
  manifest="$crate/fuzz/Cargo.toml"
  if [ "$mode" = loops ]; then
    had_lock=0; [ -e "$crate/fuzz/Cargo.lock" ] && had_lock=1
    cargo build --release --quiet --manifest-path "$manifest" --target-dir target/fuzz-loops \
      --config "patch.crates-io.libfuzzer-sys.path=\"$root/scripts/fuzz-loop\""
    # The lock resolved against the stand-in must not be mistaken for cargo-fuzz's own.
    [ "$had_lock" = 1 ] || rm -f "$crate/fuzz/Cargo.lock"
  fi
  for file in "$crate"/fuzz/fuzz_targets/*.rs; do
    name=$(basename "$file" .rs)
    echo "== $crate/$name"
    # shellcheck disable=SC2046
    if [ "$mode" = loops ]; then
      log=$(FUZZ_SECONDS=$secs FUZZ_CRASH_DIR=target/fuzz-loops/crashes \
        "target/fuzz-loops/release/$name" $(samples "$crate/$name") 2>&1 | tail -n 20) && rc=0 || rc=$?
      line=$(printf '%s\n' "$log" | grep "^$name: .* executions" || true)
      [ -n "$line" ] || line="$name: died (exit $rc) before reporting: $(printf '%s' "$log" | tail -n 3)"
    else
      # libFuzzer grows its corpus in target/fuzz-corpus/NAME, seeded with the samples, so a
      # later run starts from the coverage an earlier one reached.
      corpus="$root/target/fuzz-corpus/$(echo "$crate" | tr / _)_$name"
      mkdir -p "$corpus"
      for s in $(samples "$crate/$name"); do
        find "$s" -type f \( -name '*.xml' -o -name '*.scxml' \) -exec cp -t "$corpus" {} + 2>/dev/null || true
      done
      log=$(cd "$crate" && cargo +nightly fuzz run "$name" "$corpus" -- -max_total_time="$secs" 2>&1 | tail -n 20) && rc=0 || rc=$?
      line="$name: $(printf '%s\n' "$log" | grep -E '^(Done|#[0-9]+.*DONE)' | tail -n 1) exit $rc"
    fi
    echo "$line"
    summary+=("$crate/$line")
    [ "$rc" = 0 ] || failed=1
  done
done
echo
echo "fuzz.sh summary ($mode, $secs s per target):"
printf '  %s\n' "${summary[@]}"
exit "$failed"
