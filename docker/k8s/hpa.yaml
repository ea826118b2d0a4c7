# Renders are CPU-bound: scale on CPU between 3 and 12 replicas.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: voxel
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: voxel
  minReplicas: 3
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: { type: Utilization, averageUtilization: 70 }
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300
