# Voluntary disruptions (node drains, cluster upgrades) take one replica at a time, each
# draining its clients on SIGTERM before the next goes.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: cave-server
  labels:
    app.kubernetes.io/name: cave-server
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: cave-server
