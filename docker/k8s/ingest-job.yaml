# Fills the datasets volume that the replicas mount read-only: one `voxel ingest` per dataset,
# reading GeoTIFFs from a sources volume. Ingest writes into a temporary folder beside its target
# and renames it into place when whole, so replicas never list a half-written dataset, and a Job
# retried after a crash starts clean (the dead writer's folder is removed).
#   kubectl apply -f docker/k8s/datasets-pvc.yaml -f docker/k8s/ingest-job.yaml
#   kubectl wait --for=condition=complete job/voxel-ingest-rmnp
apiVersion: batch/v1
kind: Job
metadata:
  name: voxel-ingest-rmnp
  labels: { app: voxel, component: ingest }
spec:
  backoffLimit: 2
  activeDeadlineSeconds: 3600
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels: { app: voxel, component: ingest }
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: ingest
          image: voxel:latest
          imagePullPolicy: IfNotPresent
          command: ["/usr/local/bin/voxel"]
          # --out names the dataset folder the replicas will serve as "rmnp".
          args: ["ingest", "/sources/rmnp_dem.tif", "--imagery", "/sources/rmnp_rgb.tif",
                 "--out", "/data/datasets/rmnp"]
          resources:
            requests: { cpu: "2", memory: 2Gi }
            limits: { cpu: "2", memory: 4Gi }
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities: { drop: ["ALL"] }
          env:
            - { name: TMPDIR, value: /data/datasets }  # scratch on the same volume as the output
          volumeMounts:
            - { name: datasets, mountPath: /data/datasets }          # read-write here only
            - { name: sources, mountPath: /sources, readOnly: true }
      volumes:
        - name: datasets
          persistentVolumeClaim: { claimName: voxel-datasets }
        - name: sources
          persistentVolumeClaim: { claimName: voxel-sources, readOnly: true }
---
# The GeoTIFFs to ingest (copied in by whatever fetches them; the Job only reads them).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: voxel-sources
spec:
  accessModes: ["ReadOnlyMany"]
  resources:
    requests: { storage: 10Gi }
