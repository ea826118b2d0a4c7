#!/usr/bin/env python3
"""The deployment files say what they mean: every compose replica gets the shared settings (a
service's own `environment:` replaces a merged map unless it merges the anchor itself), the image
build context leaves out history, build trees and data, the runtime image installs no test or
benchmark packages, and the Kubernetes manifests parse with the kinds and mounts the docs name;
the image, compose and Kubernetes bind 0.0.0.0 explicitly over the loopback default."""
import json
import pathlib
import sys

import yaml

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


compose = yaml.safe_load((root / "docker/compose.yaml").read_text())
shared = compose["x-voxel"]["environment"]
replicas = {n: s for n, s in compose["services"].items() if n.startswith("voxel")}
check(len(replicas) >= 2, "compose: at least two voxel replicas")
for name, svc in replicas.items():
    env = svc.get("environment", {})
    for key, value in shared.items():
        check(env.get(key) == value, f"compose: {name} lacks shared {key}={value!r} (has {env.get(key)!r})")
    check(svc.get("read_only") is True, f"compose: {name} is not read_only")

ignored = (root / ".dockerignore").read_text().split()
for must in (".git", "build*/", "data/"):
    check(must in ignored, f".dockerignore: {must} not excluded")

dockerfile = (root / "docker/Dockerfile").read_text()
for pkg in ("libgtest-dev", "libgmock-dev", "libbenchmark-dev"):
    check(pkg not in dockerfile, f"Dockerfile: installs {pkg}")
check("-DVOXEL_TESTS=OFF" in dockerfile and "-DVOXEL_BENCHMARKS=OFF" in dockerfile,
      "Dockerfile: tests and benchmarks are not switched off")

kinds = {}
for path in sorted((root / "docker/k8s").glob("*.yaml")):
    for doc in yaml.safe_load_all(path.read_text()):
        if doc:
            kinds.setdefault(doc["kind"], []).append((path.name, doc))
check("Job" in kinds, "k8s: no ingest Job")
for name, job in kinds.get("Job", []):
    spec = job["spec"]["template"]["spec"]
    args = spec["containers"][0]["args"]
    check(args[0] == "ingest", f"k8s {name}: Job does not run voxel ingest")
    mounts = {m["name"]: m for m in spec["containers"][0]["volumeMounts"]}
    check(not mounts["datasets"].get("readOnly", False), f"k8s {name}: Job mounts datasets read-only")
for name, dep in kinds.get("Deployment", []):
    mounts = dep["spec"]["template"]["spec"]["containers"][0]["volumeMounts"]
    check(all(m.get("readOnly") for m in mounts if m["name"] == "datasets"),
          f"k8s {name}: replicas must mount datasets read-only")
    env = {e["name"]: e.get("value") for e in dep["spec"]["template"]["spec"]["containers"][0].get("env", [])}
    check(env.get("VOXEL_BIND") == "0.0.0.0", f"k8s {name}: VOXEL_BIND is not set to 0.0.0.0 explicitly")

# Safe by default (issue 29): the server's own default is loopback, so a container, whose
# clients come from outside it, sets 0.0.0.0 explicitly in the image and in compose; the image
# carries the overlays' default font, which the server opens at start (output.font).
check(json.loads((root / "config/voxel.json").read_text()).get("bind") == "127.0.0.1",
      "config/voxel.json: bind is not 127.0.0.1")
check("VOXEL_BIND=0.0.0.0" in dockerfile, "Dockerfile: VOXEL_BIND=0.0.0.0 is not set")
check(shared.get("VOXEL_BIND") == "0.0.0.0", "compose: the shared environment does not set VOXEL_BIND 0.0.0.0")
check("fonts-dejavu-core" in dockerfile, "Dockerfile: the runtime image lacks fonts-dejavu-core (output.font)")

for f in failures:
    print("FAIL:", f)
print(f"{len(failures)} problem(s) in the deployment files" if failures else "deployment files ok")
sys.exit(1 if failures else 0)
