# cave-server replicas (docker/README.md, "Kubernetes"). Stateless: a chunk is a function
# of the world spec, so pods are interchangeable and any of them serves any client.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cave-server
  labels:
    app.kubernetes.io/name: cave-server
spec:
  # The HorizontalPodAutoscaler (hpa.yaml) owns the count from here on.
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: cave-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      # Bring a new pod up (and ready) before one is taken down: capacity never drops.
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cave-server
      # Prometheus's Kubernetes discovery (the usual relabelling on these annotations)
      # scrapes every pod's HTTP listener.
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9100"
        prometheus.io/path: /metrics
    spec:
      # preStop (5 s) + the server's drain (drain_timeout_ms 3 s + close_timeout_ms 2 s)
      # is about 10 s; 30 s leaves room for a loaded node before the kubelet's SIGKILL.
      terminationGracePeriodSeconds: 30
      # Replicas on different nodes where possible, so that one node lost is one replica.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: cave-server
      securityContext:
        runAsNonRoot: true
        runAsUser: 65534  # nobody, as in the image
        runAsGroup: 65534
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: cave-server
          # Build with docker/Dockerfile and push to your registry; set the name here.
          image: cave-server:latest
          imagePullPolicy: IfNotPresent
          args:
            - --host
            - 0.0.0.0
            - --port
            - "7777"
            # = the CPU limit: the server cannot see the limit (hardware_concurrency()
            # reports the node's cores), so it is told.
            - --threads
            - "2"
            # The budget the memory request and limit below are sized from.
            - --cache-mb
            - "256"
            # /metrics, /healthz, /readyz for the probes and Prometheus; the pod's
            # address, not published by the Service.
            - --http-port
            - "9100"
            - --http-host
            - 0.0.0.0
            # One JSON object per line for the cluster's log collector.
            - --log-format
            - json
          ports:
            - name: cave
              containerPort: 7777
              protocol: TCP
            - name: http
              containerPort: 9100
              protocol: TCP
          resources:
            # Memory, from the cache budget: 256 MiB cache + 64 MiB base (the built
            # world: 58 MB resident at start, 65 MB after generating with 2 workers) +
            # 192 MiB for connections' send queues and allocator slack = 512 MiB
            # requested; the limit adds 256 MiB for bursts of slow readers (each may queue
            # up to max_send_queue_bytes, 8 MiB) before the kernel's OOM killer steps in.
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 768Mi
          # Probes ask the server's HTTP listener (server/http_listener.h). Neither route
          # generates chunks, so a replica whose workers are saturated by players still
          # answers. /readyz is 200 from the moment the server listens until SIGTERM, then
          # 503 while it drains; /healthz is 503 only if the I/O threads stop turning.
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            # Building the world takes about a second; allow 60 s on a slow node.
            periodSeconds: 2
            timeoutSeconds: 3
            failureThreshold: 30
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            # Out of the Service within about 10 s of failing; back in after one success.
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
            successThreshold: 1
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            # A restart throws the cache away: only after a minute of no answer.
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 6
          lifecycle:
            # On deletion the pod leaves the Service's endpoints while this runs, so no
            # new connection is sent to it by the time SIGTERM arrives; then the server
            # stops accepting, says Goodbye to its clients, finishes the chunks in flight
            # and exits 0. Its clients reconnect through the Service to another replica.
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
