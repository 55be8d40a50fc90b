# A Debian 12 image with ballast built from this checkout, serving the job service by default:
#   docker build -f docker/Dockerfile -t ballast .   (or: docker compose -f docker/compose.yaml up)
# It runs the same scripts/setup as the README, so the image and a checkout cannot drift apart.
# Untested here: no container engine runs on the development machines.
FROM debian:12
# Debian's Node.js and npm are fine here (the image has no other Node.js); the page needs them only to
# install plotly from web/package-lock.json.
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates nodejs npm \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/ballast
COPY . .
RUN scripts/setup --runtime && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
    && cmake --build build -j"$(nproc)" --target ballast && install -m 755 build/cli/ballast /usr/local/bin/ballast
# The database and the result folders are the service's only state: keep them on a volume.
VOLUME /var/lib/ballast
EXPOSE 8080
ENTRYPOINT ["ballast"]
# All interfaces inside the container, so writes need a token (ballast serve refuses otherwise): the file
# /run/secrets/ballast_token, a Docker secret (compose.yaml) or a file mounted there (docker run -v
# $PWD/token:/run/secrets/ballast_token:ro); its first line is the token, 16 characters or more. Publish the
# port as you see fit (compose.yaml binds it to the host's loopback only) and put TLS in front when it leaves
# the machine. `ballast serve` takes SIGTERM (docker stop) and queues its running runs again before it exits.
CMD ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/var/lib/ballast/ballast.db", \
     "--data", "/var/lib/ballast/data", "--workers", "2", "--token-file", "/run/secrets/ballast_token"]
