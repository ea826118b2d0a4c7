# Three `voxel serve` replicas behind nginx, sharing one read-only datasets volume.
#   docker compose -f docker/compose.yaml up --build
#   open http://localhost:8080/
# Put datasets (folders made by `voxel ingest`) in ./datasets beside this file, or point
# VOXEL_DATASETS_DIR at another folder.
x-voxel: &voxel
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: voxel:latest
  restart: unless-stopped
  read_only: true
  volumes:
    - ${VOXEL_DATASETS_DIR:-./datasets}:/data/datasets:ro
  environment: &voxel-env
    VOXEL_BIND: "0.0.0.0"
    VOXEL_DATASETS: /data/datasets
    VOXEL_TILE_CACHE_MB: "512"
    VOXEL_RENDER_THREADS: "0"
  expose:
    - "8080"
  stop_grace_period: 15s
  healthcheck:
    test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/readyz"]
    interval: 5s
    timeout: 2s
    retries: 3

services:
  voxel-1:
    <<: *voxel
    environment:
      # `<<: *voxel` alone would replace the shared map: merge it, then add this replica's own.
      <<: *voxel-env
      VOXEL_INSTANCE: voxel-1
  voxel-2:
    <<: *voxel
    environment:
      # `<<: *voxel` alone would replace the shared map: merge it, then add this replica's own.
      <<: *voxel-env
      VOXEL_INSTANCE: voxel-2
  voxel-3:
    <<: *voxel
    environment:
      # `<<: *voxel` alone would replace the shared map: merge it, then add this replica's own.
      <<: *voxel-env
      VOXEL_INSTANCE: voxel-3
  nginx:
    image: nginx:1.22
    depends_on:
      voxel-1: { condition: service_healthy }
      voxel-2: { condition: service_healthy }
      voxel-3: { condition: service_healthy }
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8080:8080"
