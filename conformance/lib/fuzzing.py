"""What the fuzz builds share: the instrumentation cargo-fuzz gives a Rust fuzz target
(coverage for libFuzzer), on the stable toolchain, with overflow checks and debug
assertions (used by conformance/fuzz and the test command's Rust fuzz build)."""

RUST_FUZZ_FLAGS = (
    "-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4"
    " -Cllvm-args=-sanitizer-coverage-inline-8bit-counters"
    " -Cllvm-args=-sanitizer-coverage-pc-table -Cllvm-args=-sanitizer-coverage-trace-compares"
    " --cfg fuzzing -Cdebug-assertions -Coverflow-checks"
)

#: the target triple the Rust fuzz targets are built for
RUST_FUZZ_TRIPLE = "x86_64-unknown-linux-gnu"
