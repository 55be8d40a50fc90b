# A Debian 12 image with ballast built from this checkout: docker build -f docker/Dockerfile .
FROM debian:12
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/ballast
COPY . .
RUN scripts/setup && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
    && cmake --build build -j"$(nproc)" --target ballast && install -m 755 build/cli/ballast /usr/local/bin/ballast
ENTRYPOINT ["ballast"]
