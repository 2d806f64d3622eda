# Three cave-server replicas behind HAProxy on one published port, scraped by
# Prometheus, with a provisioned Grafana dashboard (docker/README.md).
#
#   docker compose -p cave -f docker/compose.yaml up --build    then clients use HOST:7777,
#   Prometheus is on HOST:9090 and the dashboard on HOST:3000 ("Cave server")
#
# The replicas share nothing (a chunk is a function of the world spec), so any of them
# serves any client the same bytes; HAProxy (docker/haproxy.cfg) spreads connections by
# least sessions, checks each replica with the protocol's own Hello/Ping, and cuts the
# sessions of a replica that goes down so that its clients reconnect elsewhere.
# scripts/cluster-local.sh runs the same topology on loopback without a container engine.
# No top-level `name:` so that Debian 12's docker-compose (1.29) reads the file too.

services:
  cave-server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: cave-server:latest
    # As the image's default, spelled out: every interface, 2 workers (the CPU limit
    # below), a 256 MiB chunk cache (the memory limit below is sized from it), the HTTP
    # listener on 9100 for Prometheus and the health check, JSON logs.
    command: ["--host", "0.0.0.0", "--port", "7777", "--threads", "2", "--cache-mb", "256",
              "--http-port", "9100", "--http-host", "0.0.0.0", "--log-format", "json"]
    # Reachable only from the compose network (through HAProxy; 9100 by Prometheus),
    # never published.
    expose:
      - "7777"
      - "9100"
    deploy:
      replicas: 3
      resources:
        limits:
          cpus: "2"
          # 256 MiB cache + ~64 MiB base (the built world) + room for connections'
          # send queues and generation working sets; docker/README.md has the sums.
          memory: 768M
        reservations:
          cpus: "1"
          memory: 512M
    # The Kubernetes readiness probe's answer: 200 from listening until SIGTERM.
    healthcheck:
      test: ["CMD", "curl", "-fsS", "-o", "/dev/null", "http://127.0.0.1:9100/readyz"]
      interval: 5s
      timeout: 3s
      retries: 3
      start_period: 10s
    # SIGTERM: stop accepting, Goodbye to clients, finish chunks in flight (a few
    # seconds), exit 0. 15 s before compose sends SIGKILL.
    stop_signal: SIGTERM
    stop_grace_period: 15s
    restart: unless-stopped

  haproxy:
    # The same 2.6 branch as Debian 12's haproxy, which the loopback tests run.
    image: haproxy:2.6
    depends_on:
      cave-server:
        condition: service_healthy
    ports:
      - "7777:7777"
    volumes:
      - ./haproxy.cfg:/usr/local/etc/haproxy/haproxy.cfg:ro
    # The image stops with SIGUSR1 (soft stop); hard-stop-after in haproxy.cfg bounds it.
    stop_grace_period: 35s
    restart: unless-stopped

  prometheus:
    # The 2.42 release, as Debian 12's prometheus package that the tests run.
    image: prom/prometheus:v2.42.0
    command: ["--config.file=/etc/prometheus/prometheus.yml",
              "--storage.tsdb.path=/prometheus", "--storage.tsdb.retention.time=7d"]
    volumes:
      - ./prometheus.yml:/etc/prometheus/prometheus.yml:ro
    ports:
      - "9090:9090"
    restart: unless-stopped

  grafana:
    image: grafana/grafana:9.5.2
    depends_on:
      - prometheus
    environment:
      # A local dashboard: anonymous viewers, the admin password from the environment.
      GF_AUTH_ANONYMOUS_ENABLED: "true"
      GF_AUTH_ANONYMOUS_ORG_ROLE: Viewer
      GF_SECURITY_ADMIN_PASSWORD: "${GRAFANA_ADMIN_PASSWORD:-admin}"
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    ports:
      - "3000:3000"
    restart: unless-stopped
