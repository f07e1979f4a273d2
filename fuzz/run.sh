#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 60) on the machine's stable toolchain.
#   bash fuzz/run.sh [SECONDS] [TARGET…]
# cargo-fuzz needs nightly-only flags (-Z sanitizer); RUSTC_BOOTSTRAP=1 lets the stable compiler accept them.
# The targets are built optimised with debug assertions, overflow checks and AddressSanitizer (cargo fuzz's default;
# FUZZ_FLAGS=-O for a faster build without them).
# Corpora start from the repository's own inputs: the shipped scenario and sweep files, the bad-input corpora, and
# the seeds in fuzz/seeds (earlier crashes among them). Crashes land in fuzz/artifacts/TARGET/.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(scenario_file scenario_run sweep_file cli_values shard_files)
fi
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
export RUSTC_BOOTSTRAP=1
for target in "${targets[@]}"; do
    corpus=corpus/$target
    mkdir -p "$corpus"
    case $target in
        scenario_file | scenario_run)
            for f in ../scenarios/*/*.toml ../crates/scenario/tests/bad-scenarios/*.toml ../tests/bad-inputs/files/*.toml; do
                [ -f "$f" ] && cp "$f" "$corpus/$(basename "$(dirname "$f")")-$(basename "$f")"
            done ;;
        sweep_file)
            for f in ../scenarios/sweeps/*.toml ../tests/bad-inputs/files/*sweep*.toml; do
                [ -f "$f" ] && cp "$f" "$corpus/$(basename "$f")"
            done ;;
    esac
    [ -d "seeds/$target" ] && cp seeds/"$target"/* "$corpus/"
    echo "== $target: $seconds s"
    cargo fuzz run ${FUZZ_FLAGS:-} "$target" "$corpus" -- -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
        -print_final_stats=1 2>&1 | grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|==|SUMMARY|thread '.*' panicked)" || true
done
