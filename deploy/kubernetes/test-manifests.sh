#!/usr/bin/env bash
# A test of deploy/kubernetes/ without a cluster (none runs here: no container engine, no
# kind). .ci/run runs it.
#
#   deploy/kubernetes/test-manifests.sh
#
# 1. Schemas: every manifest, and the one-index Job `run.sh manifest INDEX` makes (when kubectl
#    is there), validated strictly (unknown fields refused) against the OpenAPI schemas of
#    Kubernetes 1.29 (the oldest with backoffLimitPerIndex on by default) and 1.37, by
#    kubernetes-validate from PyPI (it ships the schemas; installed into target/).
# 2. The pods' commands: every $(VAR) in the Jobs' command and args is defined (Kubernetes
#    leaves an undefined one as it is, silently), configmap.yaml's TASKS is the render Job's
#    `completions`; then the commands themselves, expanded as the kubelet expands them, run
#    with this checkout's binary for every JOB_COMPLETION_INDEX and then for the merge (at a
#    small resolution, appended to the render's options): the merged image must equal the
#    single-process render of the same passes, and with one part removed the merge must exit
#    2 (the code the merge Job's podFailurePolicy fails on) naming its passes.
# 3. The image: every path the Dockerfile copies is let in by Dockerfile.dockerignore, the
#    Jobs' commands are copied into the image's PATH, its user is the pods' runAsUser, and the
#    build context (the files the dockerignore lets in, nothing else) is a cargo workspace
#    whose every member and declared target is there (cargo metadata --locked there).
#    The image itself is not built: no container engine runs here.
#
# What it cannot test here: the image's build and a real cluster. docs/distributed.md says
# how to run both (kind, or any cluster with a ReadWriteMany storage class).
#
# Environment: CAUSTIC (the binary; default: cargo build --release, target/release/caustic).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
test_name=test-manifests
# shellcheck source=../testing.sh
. "$repo/deploy/testing.sh"
export CAUSTIC

venv=$repo/target/kubernetes-venv
if [ ! -x "$venv/bin/kubernetes-validate" ]; then
  say "installing kubernetes-validate (and PyYAML) from PyPI into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check kubernetes-validate==1.37.0 ||
    fail "pip install kubernetes-validate failed"
fi

work=$(mktemp -d /tmp/caustic-k8s.XXXXXX)
trap 'rm -rf "$work"' EXIT

# --- 1. Schemas --------------------------------------------------------------------------
manifests=("$here"/configmap.yaml "$here"/parts-pvc.yaml "$here"/render-job.yaml "$here"/merge-job.yaml)
if command -v kubectl >/dev/null; then
  "$here/run.sh" manifest 2 >"$work/render-job-index-2.yaml"
  manifests+=("$work/render-job-index-2.yaml")
else
  say "kubectl not found: the one-index Job of 'run.sh manifest INDEX' is not checked"
fi
for version in 1.29.0 1.37.0; do
  "$venv/bin/kubernetes-validate" --strict --quiet -k "$version" "${manifests[@]}" ||
    fail "a manifest does not validate against Kubernetes $version"
  say "${#manifests[@]} manifests validate strictly against Kubernetes $version"
done

# --- 2 and 3. The pods' commands, the image ------------------------------------------------
"$venv/bin/python" - "$here" "$repo" "$work" <<'PY'
import fnmatch
import json
import os
import re
import shutil
import subprocess
import sys
import tomllib

import yaml

here, repo, work = sys.argv[1:4]
caustic = os.environ["CAUSTIC"]


def say(message):
    print(f"test-manifests: {message}", file=sys.stderr)


def fail(message):
    say(f"FAILED: {message}")
    sys.exit(1)


def load(name):
    with open(os.path.join(here, name)) as f:
        return yaml.safe_load(f)


config = load("configmap.yaml")["data"]
render_job = load("render-job.yaml")
merge_job = load("merge-job.yaml")

tasks = int(config["TASKS"])
if render_job["spec"]["completions"] != tasks:
    fail(f"configmap.yaml TASKS={tasks}, render-job.yaml completions "
         f"{render_job['spec']['completions']}")
if render_job["spec"]["completionMode"] != "Indexed":
    fail("the render Job is not an Indexed Job")


def container(job):
    (c,) = job["spec"]["template"]["spec"]["containers"]
    return c


def environment(c, index):
    """The container's variables as the kubelet sets them (configMapRef, value, limits)."""
    env = {}
    for source in c.get("envFrom", []):
        if source["configMapRef"]["name"] != "caustic-run":
            fail(f"{c['name']}: envFrom names ConfigMap {source['configMapRef']['name']}")
        env.update(config)
    for var in c.get("env", []):
        if "value" in var:
            env[var["name"]] = var["value"]
        else:  # a resourceFieldRef such as limits.cpu, whose divisor is 1
            kind, resource = var["valueFrom"]["resourceFieldRef"]["resource"].split(".")
            env[var["name"]] = str(c["resources"][kind][resource])
    if index is not None:
        env["JOB_COMPLETION_INDEX"] = str(index)
    return env


def expand(words, env, who):
    def one(m):
        if m.group(0).startswith("$$"):
            return m.group(0)[1:]
        if m.group(1) not in env:
            fail(f"{who}: $({m.group(1)}) is not defined: the pod would get it literally")
        return env[m.group(1)]
    return [re.sub(r"\$\$?\(([A-Za-z_][A-Za-z0-9_]*)\)", one, w) for w in words]


parts = os.path.join(work, "parts")
bin_dir = os.path.join(repo, "deploy", "bin")
# Tiny, so that the commands run in seconds: appended to the render's own options.
small = ["--width", "48", "--height", "36", "--photons-per-pass", "2000"]


def run(words, mount):
    """Runs a pod's command here: its program from deploy/bin, /parts at `mount`."""
    program = os.path.join(bin_dir, words[0])
    if not os.access(program, os.X_OK):
        fail(f"the pods run {words[0]}, which deploy/bin does not hold")
    words = [w.replace("/parts", mount, 1) if w.startswith("/parts") else w for w in words]
    return subprocess.run([program] + words[1:], capture_output=True, text=True,
                          env=dict(os.environ, CAUSTIC=caustic))


render = container(render_job)
for index in range(tasks):
    words = expand(render["command"] + render["args"], environment(render, index),
                   f"render pod {index}")
    done = run(words + small, parts)
    if done.returncode != 0:
        fail(f"render pod {index}: {' '.join(words)}: exit {done.returncode}\n{done.stderr}")
merge = container(merge_job)
merge_words = expand(merge["command"] + merge["args"], environment(merge, None), "merge pod")
done = run(merge_words, parts)
if done.returncode != 0:
    fail(f"merge pod: {' '.join(merge_words)}: exit {done.returncode}\n{done.stderr}")
run_dir = os.path.join(parts, config["RUN"])
passes = config["PASSES"]
options = render["args"][render["args"].index("$(CPUS)") + 1:]
single = os.path.join(work, "single.exr")
subprocess.run([caustic, "render", config["SCENE"], "--passes", passes, "--pass-range",
                f"0..{passes}", "-o", single] + options + small, check=True,
               capture_output=True)
compare = subprocess.run([caustic, "compare", os.path.join(run_dir, "image.exr"), single,
                          "--json"], check=True, capture_output=True, text=True).stdout
figures = json.loads(compare)
say(f"{tasks} render pods + the merge pod: relative RMSE {figures['relative_rmse']:.3g}, "
    f"mean ratio {figures['mean_ratio']:.12g} against the single run of {passes} passes")
if not (figures["relative_rmse"] <= 1e-6 and abs(figures["mean_ratio"] - 1) <= 1e-6):
    fail("the merged image is not the single-process render of the same passes")

# One part lost: the merge pod must exit 2 (podFailurePolicy: FailJob) naming its passes.
rules = merge_job["spec"]["podFailurePolicy"]["rules"]
if not any(r["action"] == "FailJob" and r["onExitCodes"]["values"] == [2] for r in rules):
    fail("the merge Job does not fail at once on exit code 2")
lost = sorted(p for p in os.listdir(run_dir) if p.startswith("part-"))[1]
os.remove(os.path.join(run_dir, lost))
os.remove(os.path.join(run_dir, "image.exr"))
done = run(merge_words, parts)
start, end = (int(x) for x in re.findall(r"\d+", lost)[:2])
if done.returncode != 2 or f"passes {start}..{end} are missing" not in done.stderr:
    fail(f"the merge without {lost} exited {done.returncode}: {done.stderr}")
if os.path.exists(os.path.join(run_dir, "image.exr")):
    fail("the refused merge wrote an image")
say(f"without {lost}: the merge pod exits 2, '{done.stderr.strip().splitlines()[-1][:90]}...'")

# --- 3. The image ---------------------------------------------------------------------
dockerfile = open(os.path.join(here, "Dockerfile")).read()
ignore = [l.strip() for l in open(os.path.join(here, "Dockerfile.dockerignore"))
          if l.strip() and not l.startswith("#")]


def admitted(path):
    """Docker's rule: the last matching pattern wins; a pattern matches a path or a parent."""
    keep = True
    parts_ = path.split("/")
    for pattern in ignore:
        negate = pattern.startswith("!")
        pattern = pattern.lstrip("!").rstrip("/")
        if any(fnmatch.fnmatchcase("/".join(parts_[:i]), pattern)
               for i in range(1, len(parts_) + 1)):
            keep = negate
    return keep


copies = []
for line in dockerfile.splitlines():
    words = line.split()
    if words[:1] == ["COPY"] and not any(w.startswith("--from") for w in words):
        copies += words[1:-1]
for source in copies:
    if not os.path.exists(os.path.join(repo, source)):
        fail(f"the Dockerfile copies {source}, which the repository does not hold")
    if not admitted(source):
        fail(f"the Dockerfile copies {source}, which Dockerfile.dockerignore leaves out")
for program in {render["command"][0], merge["command"][0]}:
    if f"deploy/bin/{program}" not in copies or "/usr/local/bin/" not in dockerfile:
        fail(f"the image does not put {program} on its PATH")
uid = re.search(r"^USER (\d+)", dockerfile, re.M).group(1)
for job in (render_job, merge_job):
    if str(job["spec"]["template"]["spec"]["securityContext"]["runAsUser"]) != uid:
        fail(f"{job['metadata']['name']} runs as another user than the image's {uid}")

# The build context: what the build stage copies, nothing more.
context = os.path.join(work, "context")
for source in copies:
    target = os.path.join(context, source)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    if os.path.isdir(os.path.join(repo, source)):
        shutil.copytree(os.path.join(repo, source), target, dirs_exist_ok=True)
    else:
        shutil.copy(os.path.join(repo, source), target)
manifest = tomllib.load(open(os.path.join(context, "Cargo.toml"), "rb"))
for kind in ("bin", "bench", "test", "example"):
    for target in manifest.get(kind, []):
        folder = {"bin": "src/bin", "bench": "benches", "test": "tests", "example": "examples"}
        path = target.get("path") or f"{folder[kind]}/{target['name']}.rs"
        if kind == "bin" and "path" not in target:
            continue
        if not (os.path.exists(os.path.join(context, path))
                or os.path.exists(os.path.join(context, folder[kind], target["name"], "main.rs"))):
            fail(f"Cargo.toml declares the {kind} {target['name']}, whose {path} the image's "
                 "build does not copy")
done = subprocess.run(["cargo", "metadata", "--locked", "--format-version", "1"],
                      cwd=context, capture_output=True, text=True)
if done.returncode != 0:
    fail(f"the image's build context is not a whole cargo workspace:\n{done.stderr}")
say(f"Dockerfile: {len(copies)} copied paths let in by its dockerignore; the context is a "
    "whole cargo workspace; the pods' programs and user are the image's")
PY

say "passed"
