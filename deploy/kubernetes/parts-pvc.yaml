# The shared volume: every render pod writes its part here and the merge reads them all, from
# whichever nodes they run on, so it must be ReadWriteMany (NFS, CephFS, a cloud file store).
# A 1920x1080 part is ZIP-compressed: about 10 MB for one pass, 38 MB for 8 passes (83 MB
# uncompressed); the merged image as much as a part of many passes.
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
