# Loads the dashboards in /var/lib/grafana/dashboards (docker/grafana/dashboards).
apiVersion: 1
providers:
  - name: cave
    folder: Cave
    type: file
    disableDeletion: true
    allowUiUpdates: false
    options:
      path: /var/lib/grafana/dashboards
