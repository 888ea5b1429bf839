# syntax=docker/dockerfile:1
# The caustic image: the release binary, the shipped scenes, and the two scripts the
# Kubernetes Jobs run (render-task, merge-parts). Built from the repository's root:
#
#   docker build -f deploy/kubernetes/Dockerfile -t caustic:0.1.0 .
#
# Two stages: the first compiles with the Rust toolchain (the crate's Cargo.lock, --locked),
# the second is a slim Debian of the same release with the binary alone, so the image holds
# no compiler, no sources and no build cache. Dockerfile.dockerignore (beside this file) keeps
# target/ and .git out of the build context.

# The toolchain the project builds and tests with (rust-version in Cargo.toml is the floor).
ARG RUST_VERSION=1.95
ARG DEBIAN_RELEASE=bookworm

FROM rust:${RUST_VERSION}-${DEBIAN_RELEASE} AS build
WORKDIR /src
# Only what the binary is built from: the manifest, the lock file, the sources, the scenes that
# src/scenes.rs includes, benches/ and tests/integration.rs (Cargo.toml declares its [[bench]]
# and [[test]] targets, which cargo looks for even when it builds the binary alone; the test's
# modules are not needed) and the manifest and sources of the
# workspace's other member, python/ (cargo loads every member; it builds only caustic).
# deploy/kubernetes/test-manifests.sh checks this list against Cargo.toml.
COPY Cargo.toml Cargo.lock ./
COPY src src
COPY scenes scenes
COPY benches benches
COPY tests/integration.rs tests/integration.rs
COPY python/Cargo.toml python/Cargo.toml
COPY python/src python/src
# The registry and target folders are build caches (BuildKit), not layers: the binary is
# copied out of them.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked --bin caustic \
    && install -D -m 0755 target/release/caustic /out/caustic

FROM debian:${DEBIAN_RELEASE}-slim
# bash runs render-task and merge-parts; the binary needs glibc alone.
COPY --from=build /out/caustic /usr/local/bin/caustic
COPY deploy/bin/render-task deploy/bin/merge-parts /usr/local/bin/
COPY scenes /usr/share/caustic/scenes
# Not root: the parts volume must be writable by uid 10001 (the Jobs set fsGroup so).
RUN groupadd --system --gid 10001 caustic \
    && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent caustic \
    && caustic --version
USER 10001
WORKDIR /tmp
CMD ["caustic", "--help"]
