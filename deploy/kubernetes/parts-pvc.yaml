# The shared volume: every render pod writes its part here and the merge reads them all, from
# whichever nodes they run on, so it must be ReadWriteMany (NFS, CephFS, a cloud file store).
# A 1920x1080 part is 83 MB; the merged image as much again.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: caustic-parts
  labels:
    app.kubernetes.io/name: caustic
spec:
  accessModes:
    - ReadWriteMany
  resources:
    requests:
      storage: 20Gi
