# Workers: stateless, scale with `kubectl scale deployment stitchlab-worker --replicas=N`.
# Pods get SIGTERM on scale-down or eviction: the worker drains (its job checkpoints and is
# handed back) within terminationGracePeriodSeconds.
#   kubectl create secret generic stitchlab-worker-token --from-literal=token=<a worker token>
#   kubectl create configmap stitchlab-ca --from-file=ca.crt=./ca.crt
apiVersion: apps/v1
kind: Deployment
metadata:
  name: stitchlab-worker
spec:
  replicas: 4
  selector:
    matchLabels: {app: stitchlab-worker}
  template:
    metadata:
      labels: {app: stitchlab-worker}
    spec:
      terminationGracePeriodSeconds: 120
      containers:
        - name: worker
          image: stitchlab:latest
          args: [stitchlab-worker, --coordinator, "stitchlab-coordinator:7070",
                 --threads, "2", --tls-ca, /etc/stitchlab/ca/ca.crt, --log-format, json]
          env:
            - name: STITCHLAB_TOKEN
              valueFrom:
                secretKeyRef: {name: stitchlab-worker-token, key: token}
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "2", memory: 8Gi}
          volumeMounts:
            - {name: ca, mountPath: /etc/stitchlab/ca, readOnly: true}
      volumes:
        - name: ca
          configMap: {name: stitchlab-ca}
