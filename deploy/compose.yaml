# One steerlabd on one host (podman-compose, or docker compose), run as the image is meant to
# run: non-root, read-only root filesystem, every capability dropped.
#
#   podman build --format docker -f deploy/Dockerfile -t steerlab:latest .
#   cd deploy && docker compose up -d
#
# Debian 12's podman-compose 1.0.3 adds a network to host-network services, which podman
# refuses; docs/deploy.md gives the equivalent `podman run` (what podman-compose generates,
# minus that network), which tests/deploy/container.sh runs.
#
# Host network: HTTP binds the host's loopback only (127.0.0.1:${STEERLAB_HTTP_PORT}), and DDS
# runs on the host's lo interface without multicast (deploy/cyclonedds/container.xml, set by
# the STEERLAB_DDS_* variables below), so a test bench on the same host using
# deploy/cyclonedds/loopback.xml (the CLI's and steerlab-bench's default) sees its topics:
#   steerlab run pull --dds
# Nothing is reachable from other machines. For a bench elsewhere, drop network_mode,
# publish the port, and set STEERLAB_DDS_INTERFACE / STEERLAB_DDS_PEER (docs/deploy.md).
services:
  steerlabd:
    image: ${STEERLAB_IMAGE:-localhost/steerlab:latest}
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    network_mode: host
    read_only: true
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    environment:
      STEERLABD_LISTEN: "127.0.0.1:${STEERLAB_HTTP_PORT:-8080}"
      STEERLABD_DDS_DOMAIN: "${STEERLAB_DDS_DOMAIN:-0}"
      STEERLAB_DDS_AUTODETERMINE: "false"
      STEERLAB_DDS_INTERFACE: lo
      STEERLAB_DDS_MULTICAST: "false"
      STEERLAB_DDS_PEER: 127.0.0.1
    stop_signal: SIGTERM
    stop_grace_period: 15s
    restart: unless-stopped
