# bighad in a container: Debian 12, the project's own set-up script, the same CMake build as CI.
#
#   docker build -f docker/Dockerfile -t bighad .
#   docker run --rm --network host --ipc host bighad                 # loopback DDS, as on the host
#   docker run --rm -e BIGHA_DDS_INTERFACE=10.0.0.5 --network host bighad --domain-id 7
# See docker/README.md.
FROM debian:12 AS build
RUN apt-get update -qq && apt-get install -y --no-install-recommends sudo ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /src/bigha
COPY scripts/setup.sh scripts/setup.sh
RUN ./scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -G Ninja -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DBIGHA_BUILD_BENCH=OFF \
 && cmake --build build/release -j "$(nproc)" --target bighad bigha \
 && ./build/release/service/bighad --check-config

FROM debian:12
# Runtime libraries only: the same packages the set-up script installs, minus compilers and headers.
RUN apt-get update -qq && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 fastdds-tools libfcl0.7 libspdlog1.10 libfmt9 libprotobuf32 libpng16-16 \
      libyaml-cpp0.7 libcairo2 fonts-dejavu-core \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/bigha/build/release/service/bighad /usr/local/bin/bighad
COPY --from=build /src/bigha/build/release/client/bigha /usr/local/bin/bigha
COPY configs/ /etc/bigha/
# The loopback-only profile for Fast DDS tools (fastdds discovery, monitors) run inside the container.
ENV FASTRTPS_DEFAULT_PROFILES_FILE=/etc/bigha/fastdds_loopback.xml
ENV BIGHA_DOMAIN_ID=0
# Without --config bighad runs on its embedded default (the text of /etc/bigha/bighad.pbtxt).
ENTRYPOINT ["/usr/local/bin/bighad"]
