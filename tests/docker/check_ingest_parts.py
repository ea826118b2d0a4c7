#!/usr/bin/env python3
"""The partitioned-ingest manifests read as data (docs/scale.md): the Kubernetes parts Job is a
batch/v1 Job in Indexed mode whose part is JOB_COMPLETION_INDEX, as many completions as --parts,
every step on the same ReadWriteMany volume with the same options and with resources; the Slurm
script is an array job whose part is SLURM_ARRAY_TASK_ID."""
import pathlib
import re
import sys

import yaml

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


docs = list(yaml.safe_load_all((root / "docker/k8s/ingest-parts-job.yaml").read_text()))
jobs = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "Job"}
pvcs = {d["metadata"]["name"]: d for d in docs if d.get("kind") == "PersistentVolumeClaim"}
check(set(jobs) == {"voxel-ingest-plan", "voxel-ingest-parts", "voxel-ingest-finish"}, f"jobs: {sorted(jobs)}")
for job in jobs.values():
    check(job["apiVersion"] == "batch/v1", f"{job['metadata']['name']}: apiVersion {job['apiVersion']}")


def command(job):
    c = job["spec"]["template"]["spec"]["containers"][0]
    words = c["command"] + c["args"]
    return " ".join(words), c


def step_options(text):
    """The ingest options other than the step itself."""
    text = re.sub(r"--(plan|finish)\b", "", text)
    text = re.sub(r"--part \S+", "", text)
    return text.split()


parts_job = jobs.get("voxel-ingest-parts")
if parts_job:
    spec = parts_job["spec"]
    check(spec.get("completionMode") == "Indexed", "parts: completionMode is not Indexed")
    text, container = command(parts_job)
    check("--part $(JOB_COMPLETION_INDEX)" in text, "parts: the part is not JOB_COMPLETION_INDEX")
    m = re.search(r"--parts (\d+)", text)
    check(m is not None and int(m.group(1)) == spec.get("completions"), "parts: completions differ from --parts")
    check(spec.get("parallelism", 1) > 1, "parts: no parallelism")
for name, job in jobs.items():
    text, container = command(job)
    res = container.get("resources", {})
    check("cpu" in res.get("requests", {}) and "memory" in res.get("limits", {}), f"{name}: no resources")
    mounts = {m["name"]: m["mountPath"] for m in container.get("volumeMounts", [])}
    vols = {v["name"]: v["persistentVolumeClaim"]["claimName"] for v in job["spec"]["template"]["spec"]["volumes"]}
    check(vols.get("datasets") in pvcs, f"{name}: the shared volume is not the manifest's claim")
    check("/data/datasets/dem" in text and mounts.get("datasets") == "/data/datasets", f"{name}: --out not on the volume")
    check(job["spec"]["template"]["spec"]["restartPolicy"] == "Never", f"{name}: restartPolicy")
for pvc in pvcs.values():
    check("ReadWriteMany" in pvc["spec"]["accessModes"], f"{pvc['metadata']['name']}: not ReadWriteMany")
if len(jobs) == 3:
    opts = [sorted(step_options(command(jobs[n])[0])) for n in ("voxel-ingest-plan", "voxel-ingest-parts",
                                                                 "voxel-ingest-finish")]
    check(opts[0] == opts[1] == opts[2], f"the steps' options differ: {opts}")

sbatch = (root / "docker/slurm/ingest-array.sbatch").read_text()
check('--part "$SLURM_ARRAY_TASK_ID"' in sbatch, "slurm: the part is not SLURM_ARRAY_TASK_ID")
check("--array=" in sbatch and "--dependency=afterok" in sbatch, "slurm: no array / finish dependency")
check(re.search(r"^#SBATCH --cpus-per-task=\d+", sbatch, re.M) is not None, "slurm: no cpus-per-task")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
