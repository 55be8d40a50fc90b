# The job service in a container: docker compose -f docker/compose.yaml up --build
# Untested here (no container engine on the development machines); it only wraps docker/Dockerfile.
services:
  ballast:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    ports:
      - "127.0.0.1:8080:8080"   # the API has no authentication: keep it off public interfaces
    volumes:
      - ballast-state:/var/lib/ballast
    stop_grace_period: 30s
    restart: unless-stopped
volumes:
  ballast-state:
