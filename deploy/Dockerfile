# SteerLab container: build on Debian 12 with the same packages as deploy/local.sh, run
# steerlabd bound to all interfaces (the container's network is its boundary).
FROM debian:12 AS build
RUN apt-get update && apt-get install -y --no-install-recommends \
      build-essential cmake pkg-config libcjson-dev libmicrohttpd-dev libsundials-dev \
      liblapacke-dev libfftw3-dev libcminpack-dev libcmocka-dev cyclonedds-dev cyclonedds-tools \
      libcurl4-openssl-dev \
    && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release && cmake --build /build -j"$(nproc)"

FROM debian:12
RUN apt-get update && apt-get install -y --no-install-recommends \
      libcjson1 libmicrohttpd12 libsundials-cvode6 libsundials-nvecserial6 \
      libsundials-sunlinsoldense4 libsundials-sunmatrixdense4 liblapacke libfftw3-double3 \
      libcminpack1 libddsc0debian libcurl4 curl \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /build/server/steerlabd /build/clients/cli/steerlab /usr/local/bin/
COPY deploy/cyclonedds /etc/steerlab/cyclonedds
EXPOSE 8080
HEALTHCHECK CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
ENTRYPOINT ["steerlabd", "--listen", "0.0.0.0:8080", "--dds-config", "/etc/steerlab/cyclonedds/loopback.xml"]
