# The job service in a container: docker compose -f docker/compose.yaml up --build
# Untested here (no container engine on the development machines); it only wraps docker/Dockerfile.
services:
  ballast:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    ports:
      - "127.0.0.1:8080:8080"   # loopback only; a reverse proxy with TLS in front before it goes further
    volumes:
      - ballast-state:/var/lib/ballast
    secrets:
      - ballast_token           # writes need "Authorization: Bearer" with it (ballast submit --token-file)
    stop_grace_period: 30s
    restart: unless-stopped
volumes:
  ballast-state:
secrets:
  ballast_token:
    file: ./ballast_token       # make it once: head -c 24 /dev/urandom | base64 > docker/ballast_token
