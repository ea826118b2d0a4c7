# The shared datasets volume, mounted read-only by every replica.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: voxel-datasets
spec:
  accessModes: ["ReadOnlyMany"]
  resources:
    requests: { storage: 20Gi }
