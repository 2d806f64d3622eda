# Multi-stage image of the cave world server: build on Debian 12 with the same install
# script as a developer machine, then copy only the programs into a slim runtime.
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN bash scripts/install-deps.sh && bash scripts/build.sh release

FROM debian:12-slim AS runtime
RUN apt-get update && apt-get install -y --no-install-recommends \
      libprotobuf32 libspdlog1.10 libpng16-16 libxxhash0 \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/release/bin/cave-server /src/build/release/bin/cave-client /usr/local/bin/
USER nobody
ENTRYPOINT ["/usr/local/bin/cave-server"]
