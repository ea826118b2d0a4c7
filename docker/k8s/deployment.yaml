# voxel serve replicas. Datasets come read-only from a PersistentVolumeClaim (ReadOnlyMany) that
# `voxel ingest` filled; every replica answers every request (docs/api.md, "Replicas").
apiVersion: apps/v1
kind: Deployment
metadata:
  name: voxel
  labels: { app: voxel }
spec:
  replicas: 3
  selector:
    matchLabels: { app: voxel }
  strategy:
    rollingUpdate: { maxUnavailable: 0, maxSurge: 1 }
  template:
    metadata:
      labels: { app: voxel }
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM drains in-flight requests (bounded by timeouts.drain_s = 10 s); the preStop sleep
      # gives the Service time to drop the pod from its endpoints before the drain starts.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: voxel
          image: voxel:latest
          imagePullPolicy: IfNotPresent
          args: ["--port", "8080"]
          ports:
            - { name: http, containerPort: 8080 }
          env:
            - { name: VOXEL_BIND, value: "0.0.0.0" }
            - { name: VOXEL_DATASETS, value: /data/datasets }
            - { name: VOXEL_TILE_CACHE_MB, value: "512" }
            - { name: VOXEL_RENDER_THREADS, value: "2" }
            - name: VOXEL_INSTANCE
              valueFrom: { fieldRef: { fieldPath: metadata.name } }
          readinessProbe:
            httpGet: { path: /readyz, port: http }
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet: { path: /healthz, port: http }
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              exec: { command: ["/bin/sleep", "5"] }
          resources:
            requests: { cpu: "2", memory: 768Mi }
            limits: { cpu: "2", memory: 1536Mi }
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: { drop: ["ALL"] }
          volumeMounts:
            - { name: datasets, mountPath: /data/datasets, readOnly: true }
      volumes:
        - name: datasets
          persistentVolumeClaim:
            claimName: voxel-datasets
            readOnly: true
