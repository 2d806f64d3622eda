# Multi-stage image of the cave world server (docker/README.md).
#
#   docker build -f docker/Dockerfile -t cave-server .      (from the repository root)
#
# Stage 1 builds on Debian 12 with the same install script as a developer machine, so
# the image's programs are the ones the tests ran against (same compiler, same flags:
# chunk bytes and hashes are bit-exact only within one build). Stage 2 is a slim
# runtime with the shared libraries those programs link and nothing else: no compiler,
# no sources.
FROM debian:12 AS build
# Parallel compile jobs; the default suits a small build machine.
ARG JOBS=2
WORKDIR /src
COPY . .
RUN bash scripts/install-deps.sh \
    && cmake --preset release -DCAVE_BUILD_TESTS=OFF -DCAVE_BUILD_BENCHMARKS=OFF >/dev/null \
    && cmake --build build/release --target cave-server cave-client -j "${JOBS}"

FROM debian:12-slim AS runtime
# Exactly what `ldd` lists for cave-server and cave-client (libfmt9 comes with spdlog),
# and curl for the HTTP health check below.
RUN apt-get update && apt-get install -y --no-install-recommends \
      libprotobuf32 libspdlog1.10 libpng16-16 libxxhash0 libcivetweb1 curl \
    && rm -rf /var/lib/apt/lists/*
# cave-client goes along for `cave-client health`, the protocol-level check.
COPY --from=build /src/build/release/bin/cave-server /src/build/release/bin/cave-client /usr/local/bin/
USER nobody
# 7777: the chunk protocol; 9100: HTTP (/metrics, /healthz, /readyz).
EXPOSE 7777 9100
# The server needs nothing on disk: the world is built in (or a spec file mounted and
# named with --world), the cache lives in memory (its budget: --cache-mb).
ENTRYPOINT ["/usr/local/bin/cave-server"]
# In a container the server must listen on every interface, not the 127.0.0.1 default.
# --threads: hardware_concurrency() reports the node's cores, not the container's CPU
# limit, so say how many workers to run.
CMD ["--host", "0.0.0.0", "--port", "7777", "--threads", "2", "--cache-mb", "256", \
     "--http-port", "9100", "--http-host", "0.0.0.0", "--log-format", "json"]
# On SIGTERM the server stops accepting, drains (about 5 s at most) and exits 0.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=5s --timeout=3s --start-period=10s --retries=3 \
  CMD ["curl", "-fsS", "-o", "/dev/null", "http://127.0.0.1:9100/readyz"]
