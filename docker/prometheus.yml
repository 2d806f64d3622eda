# Prometheus for docker/compose.yaml: every cave-server replica's /metrics.
# Docker's DNS answers the service name with one A record per replica, so the replicas
# are found (and followed as they come and go) without listing them.
global:
  scrape_interval: 15s
  scrape_timeout: 5s
  evaluation_interval: 15s

scrape_configs:
  - job_name: cave
    metrics_path: /metrics
    dns_sd_configs:
      - names: ["cave-server"]
        type: A
        port: 9100
        refresh_interval: 15s
