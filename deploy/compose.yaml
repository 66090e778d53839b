# One steerlabd on port 8080 of the host's loopback.
services:
  steerlabd:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    ports:
      - "127.0.0.1:8080:8080"
    restart: unless-stopped
