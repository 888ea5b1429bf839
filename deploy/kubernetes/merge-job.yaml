# The merge: once the render Job is complete (run.sh waits for its Complete condition;
# Kubernetes has no dependency between Jobs), one pod merges the parts in /parts/RUN into
# /parts/RUN/image.exr and error.exr (deploy/bin/merge-parts). A missing or foreign part is
# bad input, exit 2, named in the pod's log; nothing is written then, and the Job fails at
# once rather than retrying.
apiVersion: batch/v1
kind: Job
metadata:
  name: caustic-merge
  labels:
    app.kubernetes.io/name: caustic
    app.kubernetes.io/component: merge
spec:
  completions: 1
  backoffLimit: 2
  podFailurePolicy:
    rules:
      - action: FailJob
        onExitCodes:
          containerName: merge
          operator: In
          values: [2]
  template:
    metadata:
      labels:
        app.kubernetes.io/name: caustic
        app.kubernetes.io/component: merge
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: merge
          image: caustic:0.1.0
          command: [merge-parts]
          args:
            - /parts/$(RUN)
            - $(PASSES)
          envFrom:
            - configMapRef:
                name: caustic-run
          # One part and a double-precision accumulator in memory, whatever the number of
          # parts: 0.5 GB at 1920x1080 (docs/distributed.md); one core (it reads in order).
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: parts
              mountPath: /parts
      volumes:
        - name: parts
          persistentVolumeClaim:
            claimName: caustic-parts
