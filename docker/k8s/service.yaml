# The replicas behind one TCP address: Kubernetes' own L4 balancer (kube-proxy), in the
# role HAProxy has in compose.yaml. Only ready pods (readinessProbe) receive connections.
apiVersion: v1
kind: Service
metadata:
  name: cave-server
  labels:
    app.kubernetes.io/name: cave-server
spec:
  # Game clients are outside the cluster; use ClusterIP (and an Ingress controller with
  # TCP support, e.g. HAProxy's, configured as docker/haproxy.cfg) to keep it internal.
  type: LoadBalancer
  # Keep the client's address visible to the server's logs and avoid a second hop.
  externalTrafficPolicy: Local
  # No affinity: a client that reconnects may land anywhere and gets the same hashes.
  sessionAffinity: None
  selector:
    app.kubernetes.io/name: cave-server
  ports:
    - name: cave
      port: 7777
      targetPort: cave
      protocol: TCP
