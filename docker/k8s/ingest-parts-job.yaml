# A partitioned ingest (docs/scale.md) as three Jobs on one ReadWriteMany volume: the plan, an
# Indexed Job whose pods each run one part (JOB_COMPLETION_INDEX is the part), and the finish.
# Every step has the same options; the parts run on any node, in any order, and a pod that dies
# is retried (a part can be re-run without harm).
#   kubectl apply -f docker/k8s/ingest-parts-job.yaml            # the volume and the plan
#   kubectl wait --for=condition=complete job/voxel-ingest-plan
#   kubectl apply -f ...parts and finish (the documents below, in order, each after the last completes)
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: voxel-ingest-shared
spec:
  accessModes: ["ReadWriteMany"]  # NFS, CephFS, Lustre, EFS...: every part's node writes here
  resources:
    requests: { storage: 500Gi }
---
apiVersion: batch/v1
kind: Job
metadata:
  name: voxel-ingest-plan
  labels: { app: voxel, component: ingest, step: plan }
spec:
  backoffLimit: 2
  template:
    metadata:
      labels: { app: voxel, component: ingest, step: plan }
    spec:
      restartPolicy: Never
      containers:
        - name: plan
          image: voxel:latest
          command: ["/usr/local/bin/voxel"]
          args: ["ingest", "/vsicurl/https://example.org/dem.vrt", "--out", "/data/datasets/dem",
                 "--parts", "64", "--plan"]
          resources:
            requests: { cpu: "1", memory: 1Gi }
            limits: { cpu: "2", memory: 2Gi }
          volumeMounts:
            - { name: datasets, mountPath: /data/datasets }
      volumes:
        - name: datasets
          persistentVolumeClaim: { claimName: voxel-ingest-shared }
---
apiVersion: batch/v1
kind: Job
metadata:
  name: voxel-ingest-parts
  labels: { app: voxel, component: ingest, step: part }
spec:
  completionMode: Indexed
  completions: 64   # = --parts
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    metadata:
      labels: { app: voxel, component: ingest, step: part }
    spec:
      restartPolicy: Never
      containers:
        - name: part
          image: voxel:latest
          command: ["/usr/local/bin/voxel"]
          # The pod's completion index is the part (the Job controller sets JOB_COMPLETION_INDEX in
          # the container's environment; Kubernetes expands $(VAR) in args).
          args: ["ingest", "/vsicurl/https://example.org/dem.vrt", "--out", "/data/datasets/dem",
                 "--parts", "64", "--part", "$(JOB_COMPLETION_INDEX)"]
          resources:
            requests: { cpu: "2", memory: 2Gi }
            limits: { cpu: "2", memory: 3Gi }
          volumeMounts:
            - { name: datasets, mountPath: /data/datasets }
      volumes:
        - name: datasets
          persistentVolumeClaim: { claimName: voxel-ingest-shared }
---
apiVersion: batch/v1
kind: Job
metadata:
  name: voxel-ingest-finish
  labels: { app: voxel, component: ingest, step: finish }
spec:
  backoffLimit: 2
  template:
    metadata:
      labels: { app: voxel, component: ingest, step: finish }
    spec:
      restartPolicy: Never
      containers:
        - name: finish
          image: voxel:latest
          command: ["/usr/local/bin/voxel"]
          args: ["ingest", "/vsicurl/https://example.org/dem.vrt", "--out", "/data/datasets/dem",
                 "--parts", "64", "--finish"]
          resources:
            requests: { cpu: "2", memory: 2Gi }
            limits: { cpu: "2", memory: 3Gi }
          volumeMounts:
            - { name: datasets, mountPath: /data/datasets }
      volumes:
        - name: datasets
          persistentVolumeClaim: { claimName: voxel-ingest-shared }
