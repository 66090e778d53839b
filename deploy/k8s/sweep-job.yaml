# A large sweep sharded over an Indexed Job: pod K of N runs `steerlab sweep SPEC --shard K/N`
# (K counts from 1; JOB_COMPLETION_INDEX from 0) and writes its shard; `steerlab merge` over
# the shards gives exactly the unsharded analysis.
apiVersion: batch/v1
kind: Job
metadata:
  name: steerlab-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: steerlab:latest
          command: ["/bin/sh", "-c"]
          args:
            - steerlab sweep /spec/sweep.json --shard "$((JOB_COMPLETION_INDEX + 1))/8" --json
              > /out/shard-${JOB_COMPLETION_INDEX}.json
          volumeMounts:
            - {name: spec, mountPath: /spec}
            - {name: out, mountPath: /out}
      volumes:
        - name: spec
          configMap: {name: steerlab-sweep-spec}
        - name: out
          persistentVolumeClaim: {claimName: steerlab-sweep-out}
