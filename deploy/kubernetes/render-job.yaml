# The render: an Indexed Job. Pod k (JOB_COMPLETION_INDEX = k) renders task k's share of the
# passes, passes floor(k*PASSES/TASKS) .. floor((k+1)*PASSES/TASKS), as a part in /parts/RUN
# (deploy/bin/render-task). Pass i depends only on the scene, its settings, the seed and i,
# so a pod that is retried, on any node, writes the same part again.
apiVersion: batch/v1
kind: Job
metadata:
  name: caustic-render
  labels:
    app.kubernetes.io/name: caustic
    app.kubernetes.io/component: render
spec:
  completionMode: Indexed
  completions: 4  # = TASKS in configmap.yaml
  parallelism: 4  # pods at once
  # Each index is retried on its own (Kubernetes 1.29+); the Job fails once an index has
  # failed 3 times.
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  podFailurePolicy:
    rules:
      # Bad input (a scene that does not load, a bad option): a retry fails the same way.
      - action: FailJob
        onExitCodes:
          containerName: render
          operator: In
          values: [2]
      # Evicted, preempted, its node drained: not the task's fault, run it again uncounted.
      # (caustic took the SIGTERM, wrote the passes it had done and exited 3; the retry
      # renders the whole range again over that part.)
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
            status: "True"
  template:
    metadata:
      labels:
        app.kubernetes.io/name: caustic
        app.kubernetes.io/component: render
    spec:
      restartPolicy: Never
      # SIGTERM first: caustic finishes nothing more, writes the part of the passes done.
      terminationGracePeriodSeconds: 60
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: render
          image: caustic:0.1.0
          command: [render-task]
          args:
            - $(SCENE)
            - /parts/$(RUN)
            - $(PASSES)
            - $(TASKS)
            - $(JOB_COMPLETION_INDEX)
            - --threads
            - $(CPUS)
            # caustic render's options, the same for every task:
            - --integrator
            - progressive
          envFrom:
            - configMapRef:
                name: caustic-run
          env:
            # One render thread per core of the pod's limit.
            - name: CPUS
              valueFrom:
                resourceFieldRef:
                  containerName: render
                  resource: limits.cpu
                  divisor: "1"
          resources:
            requests:
              cpu: "4"
              memory: 4Gi
            limits:
              cpu: "4"
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: parts
              mountPath: /parts
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: parts
          persistentVolumeClaim:
            claimName: caustic-parts
        - name: tmp
          emptyDir: {}
