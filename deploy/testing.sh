# What the tests of deploy/ share; sourced, not run. Before sourcing, set `test_name` (the test's
# name in its messages) and `repo` (the checkout).
#
# say, fail: a message, and a failure (exit 1), to stderr under the test's name.
# CAUSTIC: the binary to test, as given, or else this checkout's release binary, built here.

say() { echo "$test_name: $*" >&2; }
fail() {
  say "FAILED: $*"
  exit 1
}

if [ -z "${CAUSTIC:-}" ]; then
  (cd "$repo" && cargo build --release --locked --quiet)
  CAUSTIC=$repo/target/release/caustic
fi
