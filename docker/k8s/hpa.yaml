# More replicas when generation keeps the CPUs busy (cold regions are CPU-bound: ~40 ms
# of one core per chunk); fewer when it does not.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: cave-server
  labels:
    app.kubernetes.io/name: cave-server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: cave-server
  # Three keep one lost node or one rolling update from halving capacity.
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          # Of the request (1 CPU): scale out while a replica still has headroom, since a
          # new pod starts with a cold cache.
          averageUtilization: 70
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 30
      policies:
        - type: Pods
          value: 2
          periodSeconds: 60
    # Removing a replica drains and moves its players (and loses its cache): slowly,
    # one pod at a time, after ten minutes of low load.
    scaleDown:
      stabilizationWindowSeconds: 600
      policies:
        - type: Pods
          value: 1
          periodSeconds: 120
