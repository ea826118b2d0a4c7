# Multi-stage build of `voxel` on Debian 12. The runtime image holds the binary, its shared
# libraries and the default config; datasets come from a (read-only) volume at /data/datasets.
#   docker build -f docker/Dockerfile -t voxel .
#   docker run -p 8080:8080 -v "$PWD/datasets:/data/datasets:ro" voxel

FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config ca-certificates \
      libpng-dev zlib1g-dev libcli11-dev nlohmann-json3-dev \
      libgdal-dev libgeographiclib-dev libcpp-httplib-dev libarchive-dev libssl-dev \
      libisal-dev libdeflate-dev libturbojpeg0-dev libwebp-dev \
      libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libfreetype-dev \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DVOXEL_TESTS=OFF -DVOXEL_BENCHMARKS=OFF \
    && cmake --build /build -j"$(nproc)" --target voxel \
    && strip /build/app/voxel

FROM debian:12-slim AS runtime
# Runtime libraries only (the -dev packages' shared objects).
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libpng16-16 zlib1g libgdal32 libgeographiclib23 libcpp-httplib0.11 libarchive13 ca-certificates curl \
      libisal2 libdeflate0 libturbojpeg0 libwebp7 libavcodec59 libavformat59 libavutil57 libswscale6 \
      libfreetype6 fonts-dejavu-core \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin voxel \
    && mkdir -p /data/datasets /etc/voxel
COPY --from=build /build/app/voxel /usr/local/bin/voxel
COPY config/voxel.json /etc/voxel/voxel.json
# Named colour ramps for `voxel ingest --relief-colors NAME` (looked up beside the program).
COPY config/relief /usr/local/share/voxel/relief
USER voxel
# The image listens on every interface (the config file defaults to loopback only).
ENV VOXEL_DATASETS=/data/datasets VOXEL_BIND=0.0.0.0
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=2s --retries=3 CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
# SIGTERM drains in-flight requests, then the process exits 0.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/voxel", "serve", "--config", "/etc/voxel/voxel.json"]
