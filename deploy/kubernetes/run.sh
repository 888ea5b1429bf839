#!/usr/bin/env bash
# Runs a render on Kubernetes (kubectl's current context and namespace):
#
#   deploy/kubernetes/run.sh                 the ConfigMap, the shared volume, the Indexed render
#                                            Job and, once it is complete, the merge Job
#   deploy/kubernetes/run.sh rerun INDEX     one index again by hand, then the merge
#   deploy/kubernetes/run.sh manifest INDEX  print that one-index Job (no cluster needed)
#
# Edit configmap.yaml (scene, folder, passes, tasks) and render-job.yaml (completions =
# TASKS, the caustic options, the image, the pods' cores) first. The merged image is
# /parts/RUN/image.exr on the volume; the merge's summary is printed at the end.
#
# Kubernetes has no dependency between Jobs, so this script is the `afterok`: it waits for the
# render Job's Complete condition, or stops at its Failed one naming the failed indexes. The
# Job retries each failed index by itself (backoffLimitPerIndex); `rerun INDEX` is for an index
# whose retries ran out or whose part was lost. The re-run is render-job.yaml itself with the
# index fixed (a one-pod Job caustic-render-INDEX whose JOB_COMPLETION_INDEX is INDEX): the
# same command, image and options, so the same part, byte for byte.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
timeout=${TIMEOUT:-86400}

field() { # FILE JSONPATH: a field of a manifest, read without a cluster
  kubectl patch --local -f "$1" --type=merge -p '{}' -o "jsonpath=$2"
}

# The render Job with its index fixed to $1.
one_index_job() {
  kubectl patch --local -f "$here/render-job.yaml" --type=json -o yaml -p "[
    {\"op\": \"replace\", \"path\": \"/metadata/name\", \"value\": \"caustic-render-$1\"},
    {\"op\": \"remove\", \"path\": \"/spec/completionMode\"},
    {\"op\": \"remove\", \"path\": \"/spec/backoffLimitPerIndex\"},
    {\"op\": \"remove\", \"path\": \"/spec/maxFailedIndexes\"},
    {\"op\": \"replace\", \"path\": \"/spec/completions\", \"value\": 1},
    {\"op\": \"replace\", \"path\": \"/spec/parallelism\", \"value\": 1},
    {\"op\": \"add\", \"path\": \"/spec/backoffLimit\", \"value\": 2},
    {\"op\": \"add\", \"path\": \"/spec/template/spec/containers/0/env/-\",
     \"value\": {\"name\": \"JOB_COMPLETION_INDEX\", \"value\": \"$1\"}}
  ]"
}

# Waits for Job $1 to be Complete (returns 0) or Failed (returns 1).
wait_job() {
  local deadline=$((SECONDS + timeout)) conditions
  while [ "$SECONDS" -lt "$deadline" ]; do
    conditions=$(kubectl get job "$1" -o 'jsonpath={range .status.conditions[?(@.status=="True")]}{.type}{" "}{end}')
    case " $conditions " in
      *" Complete "*) return 0 ;;
      *" Failed "*) return 1 ;;
    esac
    sleep 10
  done
  echo "run.sh: job $1 not finished after $timeout s" >&2
  return 1
}

merge() {
  kubectl delete job caustic-merge --ignore-not-found
  kubectl apply -f "$here/merge-job.yaml"
  if ! wait_job caustic-merge; then
    kubectl logs job/caustic-merge >&2 || true
    echo "run.sh: the merge failed (its log above names what is missing)" >&2
    exit 1
  fi
  kubectl logs job/caustic-merge
}

index_arg() {
  [[ ${1:-} =~ ^[0-9]+$ ]] || { echo "run.sh: INDEX must be a whole number, found '${1:-}'" >&2; exit 2; }
}

case ${1:-} in
  manifest)
    index_arg "${2:-}"
    one_index_job "$2"
    ;;
  rerun)
    index_arg "${2:-}"
    kubectl delete job "caustic-render-$2" --ignore-not-found
    one_index_job "$2" | kubectl apply -f -
    wait_job "caustic-render-$2" || { echo "run.sh: index $2 failed again (kubectl logs job/caustic-render-$2)" >&2; exit 1; }
    merge
    ;;
  "")
    tasks=$(field "$here/configmap.yaml" '{.data.TASKS}')
    completions=$(field "$here/render-job.yaml" '{.spec.completions}')
    if [ "$tasks" != "$completions" ]; then
      echo "run.sh: configmap.yaml says TASKS=$tasks but render-job.yaml has completions: $completions" >&2
      exit 2
    fi
    kubectl apply -f "$here/configmap.yaml" -f "$here/parts-pvc.yaml"
    kubectl delete job caustic-render caustic-merge --ignore-not-found
    kubectl apply -f "$here/render-job.yaml"
    if ! wait_job caustic-render; then
      failed=$(kubectl get job caustic-render -o 'jsonpath={.status.failedIndexes}')
      echo "run.sh: the render Job failed (failed indexes: ${failed:-?}); see kubectl logs," \
        "then deploy/kubernetes/run.sh rerun INDEX for each" >&2
      exit 1
    fi
    merge
    ;;
  *)
    echo "usage: run.sh | run.sh rerun INDEX | run.sh manifest INDEX" >&2
    exit 2
    ;;
esac
