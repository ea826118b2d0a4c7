# The shared datasets volume: written by the ingest Job (ingest-job.yaml, ReadWriteOnce, one
# writer) and mounted read-only by every replica (ReadOnlyMany); the storage class must offer both
# (NFS, CephFS and most file-backed classes do).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: voxel-datasets
spec:
  accessModes: ["ReadWriteOnce", "ReadOnlyMany"]
  resources:
    requests: { storage: 20Gi }
