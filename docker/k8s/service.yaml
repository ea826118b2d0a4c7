apiVersion: v1
kind: Service
metadata:
  name: voxel
  labels: { app: voxel }
spec:
  selector: { app: voxel }
  ports:
    - { name: http, port: 80, targetPort: http }
