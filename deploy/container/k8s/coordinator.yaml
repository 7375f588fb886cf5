# The coordinator: one replica (it is the only process that opens the SQLite database), its
# database on a persistent volume. Tokens and the TLS key pair come from Secrets:
#   kubectl create secret generic stitchlab-tokens --from-file=tokens=./tokens
#   kubectl create secret tls stitchlab-tls --cert=server.crt --key=server.key
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: stitchlab-coordinator
spec:
  serviceName: stitchlab-coordinator
  replicas: 1
  selector:
    matchLabels: {app: stitchlab-coordinator}
  template:
    metadata:
      labels: {app: stitchlab-coordinator}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9470"
    spec:
      terminationGracePeriodSeconds: 30
      containers:
        - name: stitchlabd
          image: stitchlab:latest
          args: [stitchlabd, --db, /var/lib/stitchlab/stitchlab.db,
                 --tokens, /etc/stitchlab/tokens/tokens, --listen, "0.0.0.0:7070",
                 --allow-remote, --tls-cert, /etc/stitchlab/tls/tls.crt,
                 --tls-key, /etc/stitchlab/tls/tls.key, --metrics-listen, "0.0.0.0:9470",
                 --log-format, json]
          ports:
            - {name: grpc, containerPort: 7070}
            - {name: metrics, containerPort: 9470}
          readinessProbe:
            httpGet: {path: /healthz, port: metrics}
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /var/lib/stitchlab}
            - {name: tokens, mountPath: /etc/stitchlab/tokens, readOnly: true}
            - {name: tls, mountPath: /etc/stitchlab/tls, readOnly: true}
      volumes:
        - name: tokens
          secret: {secretName: stitchlab-tokens}
        - name: tls
          secret: {secretName: stitchlab-tls}
  volumeClaimTemplates:
    - metadata: {name: data}
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 50Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: stitchlab-coordinator
spec:
  selector: {app: stitchlab-coordinator}
  ports:
    - {name: grpc, port: 7070}
    - {name: metrics, port: 9470}
