#!/usr/bin/env python3
"""Peer comparison: how long caustic's progressive integrator and Mitsuba 3 take to reach a given
error, side by side on one machine, scene by scene.

Run through bench/peer/run.sh, which sets up Mitsuba (and matplotlib) in a virtual environment
and builds caustic. See README.md beside this file for the method.

1. A converged reference per scene, rendered by Mitsuba in passes with distinct seeds and cached
   outside the repository (or imported from a long render made elsewhere); its own noise comes
   from its two independent halves.
2. A ladder of budgets per renderer: Mitsuba at increasing spp (one render call each, in this
   process), caustic at increasing `--passes` (one process each).
3. The error of every image: the relative RMSE `sqrt(mean((a - b)^2)) / mean(b)` over every
   channel of the pixels the reference can see (`caustic compare`, its `relative_rmse`),
   unclamped, as measured and corrected for the reference's own noise.
4. For each target error, the time each renderer needs, their ratio and the issue's requirement;
   an error-against-time plot per scene.
"""
import argparse
import datetime
import hashlib
import json
import math
import os
import pathlib
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
TARGETS = (0.10, 0.05, 0.02)
# Seeds: the reference's own passes use 0, 1, 2, ... (as tests/reference/render_references.py
# and an imported long render do), passes this script adds to a reference start at
# REFERENCE_EXTRA_SEED, the Mitsuba ladder at MITSUBA_LADDER_SEED, caustic's at
# CAUSTIC_LADDER_SEED: no two images share samples.
REFERENCE_EXTRA_SEED = 500_000
MITSUBA_LADDER_SEED = 1_000_000
WARMUP_SEED = 999_999
CAUSTIC_LADDER_SEED = 1_000

# The scenes. `mask`: which pixels the reference can see ("specular": not those whose camera
# rays meet glass or a mirror first, which a particle tracer leaves black, `caustic compare
# --scene`; "none": every pixel). `required`: the targets, as the least ratio
# Mitsuba time / caustic time at that error. `unbiased`: Mitsuba's ladder integrator is
# unbiased, so its time to an error below its longest run extrapolates as 1/sqrt(t).
SCENES = {
    "seed": {
        "xml": "tests/reference/seed_spheres_pbr.xml",
        "title": "physically based seed scene (point light, tinted glass ball)",
        "mask": "specular",
        "defines": {},
        "reference_integrator": "ptracer",
        "mitsuba_integrator": "ptracer",
        "required": {0.05: 20.0, 0.02: 5.0},
        "unbiased": True,
        "reference_noise": 0.02,
        "reference_seconds": 1800.0,
        "plot": "peer_seed_pbr.png",
    },
    "cbox": {
        "xml": "bench/peer/cbox_spheres.xml",
        "title": "Cornell box with a mirror and a glass sphere (area light)",
        "mask": "none",
        "defines": {"integrator": "path"},
        "reference_integrator": "path",
        "mitsuba_integrator": "path",
        "required": {0.05: 1.0},
        "unbiased": True,
        "reference_noise": 0.01,
        "reference_seconds": 3600.0,
        "plot": "peer_cbox.png",
    },
}

FULL = {
    "mitsuba_spp": "16,32,64,128,256,512,1024,2048,4096,8192",
    "caustic_passes": ",".join(str(2 ** i) for i in range(13)),
    "max_point_seconds": 120.0,
}
QUICK = {
    "mitsuba_spp": "16,32,64",
    "caustic_passes": "1,2,4,8",
    "max_point_seconds": 15.0,
}


def log(*a):
    print("peer:", *a, file=sys.stderr, flush=True)


def ints(text):
    return [int(float(x)) for x in text.split(",") if x.strip()]


def named(items, what):
    """`NAME=VALUE` items into a dict, NAME one of SCENES."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or name not in SCENES:
            raise SystemExit(f"peer: {what} {item!r}: expected NAME=VALUE with NAME one of {', '.join(SCENES)}")
        out[name] = value
    return out


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="bench/peer/run.sh", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default=",".join(SCENES),
                    help=f"comma-separated scenes to run (default all: {', '.join(SCENES)})")
    ap.add_argument("--caustic", type=pathlib.Path, default=REPO / "target/release/caustic",
                    help="caustic binary (run.sh builds target/release/caustic)")
    ap.add_argument("--variant", default=os.environ.get("CAUSTIC_MITSUBA_VARIANT", "llvm_ad_rgb"))
    ap.add_argument("--quick", action="store_true",
                    help="short ladders and a small reference budget: checks the pipeline in a few minutes")
    ap.add_argument("--cache-dir", type=pathlib.Path,
                    default=pathlib.Path(os.environ.get("CAUSTIC_PEER_CACHE",
                                                        pathlib.Path.home() / ".cache/caustic-peer")),
                    help="where references are kept (default $CAUSTIC_PEER_CACHE or ~/.cache/caustic-peer)")
    ap.add_argument("--reference-dir", action="append", metavar="NAME=DIR",
                    help="import a long reference render of scene NAME from DIR (ref.exr, half_a.npy, half_b.npy, "
                         "meta.json: the mean of passes with seeds 0..k-1, even seeds in half A, odd in B); "
                         "re-imported whenever DIR holds more passes; never modified")
    ap.add_argument("--reference-seconds", action="append", metavar="NAME=S",
                    help="most seconds this run spends adding passes to scene NAME's reference "
                         "(defaults: " + ", ".join(f"{k} {v['reference_seconds']:g}" for k, v in SCENES.items())
                         + "; --quick 20)")
    ap.add_argument("--reference-noise", action="append", metavar="NAME=E",
                    help="add reference passes until its own noise (relative RMSE of the full image, from its "
                         "halves) is at most E (defaults: "
                         + ", ".join(f"{k} {v['reference_noise']:g}" for k, v in SCENES.items()) + ")")
    ap.add_argument("--reference-pass-spp", type=int, default=64, help="spp per reference pass (default 64)")
    ap.add_argument("--reference-only", action="store_true",
                    help="make or extend the references, then stop (they need no quiet machine; the ladders do)")
    ap.add_argument("--mitsuba-spp", help=f"Mitsuba ladder, spp (default {FULL['mitsuba_spp']})")
    ap.add_argument("--caustic-passes", help=f"caustic ladder, --passes (default {FULL['caustic_passes']})")
    ap.add_argument("--caustic-arg", action="append", default=[], metavar="ARG",
                    help="extra argument to every `caustic render` of the ladder (repeatable; e.g. "
                         "--caustic-arg=--photons-per-pass=200000); recorded with the run")
    ap.add_argument("--max-point-seconds", type=float,
                    help="end a ladder before a point predicted to take longer than this "
                         f"(default {FULL['max_point_seconds']:g})")
    ap.add_argument("--stop-fraction", type=float, default=0.75,
                    help="end a ladder after a point whose corrected error is below this fraction of the "
                         "smallest target (default 0.75)")
    ap.add_argument("--repeats", type=int, default=3,
                    help="timings per ladder point, median taken (default 3)")
    ap.add_argument("--repeat-under", type=float, default=20.0,
                    help="time a point only once when its first run took longer than this many seconds "
                         "(default 20; 0: always --repeats)")
    ap.add_argument("--quiet-below", type=float, default=0.0,
                    help="before each timed run, wait until the machine's CPUs were less than this fraction "
                         "busy over 2 s (e.g. 0.1; default 0: do not wait)")
    ap.add_argument("--quiet-wait-max", type=float, default=1800.0,
                    help="longest wait for --quiet-below before timing anyway (default 1800 s)")
    ap.add_argument("--plots", type=pathlib.Path, metavar="DIR",
                    help="write each scene's error-against-time plot (PNG) into DIR")
    ap.add_argument("--keep-images", type=pathlib.Path, help="keep every ladder image in this directory")
    ap.add_argument("--json", type=pathlib.Path, dest="json_out", help="also write all results to this JSON file")
    ap.add_argument("--extend", type=pathlib.Path, metavar="FILE",
                    help="add points to the ladders of a saved --json run instead of starting one: for each of "
                         "--scenes, the --caustic-passes and --mitsuba-spp given (only those given), against "
                         "the run's references, each with the seed the ladder's next index has; the points "
                         "are marked `appended` with the time and load; the result is written back to FILE "
                         "(or --json)")
    ap.add_argument("--from-json", type=pathlib.Path,
                    help="render nothing: recompute the times to target, print the tables and draw the plots "
                         "of a saved --json run")
    args = ap.parse_args(argv)
    args.given = {k for k in ("mitsuba_spp", "caustic_passes") if getattr(args, k) is not None}
    preset = QUICK if args.quick else FULL
    for k, v in preset.items():
        if getattr(args, k) is None:
            setattr(args, k, v)
    args.mitsuba_spp = ints(args.mitsuba_spp)
    args.caustic_passes = ints(args.caustic_passes)
    args.scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
    for s in args.scenes:
        if s not in SCENES:
            ap.error(f"unknown scene {s!r} (known: {', '.join(SCENES)})")
    args.reference_dir = {k: pathlib.Path(v) for k, v in named(args.reference_dir, "--reference-dir").items()}
    seconds = {k: float(v) for k, v in named(args.reference_seconds, "--reference-seconds").items()}
    noise = {k: float(v) for k, v in named(args.reference_noise, "--reference-noise").items()}
    args.reference_seconds = {k: seconds.get(k, 20.0 if args.quick else SCENES[k]["reference_seconds"])
                              for k in SCENES}
    args.reference_noise = {k: noise.get(k, SCENES[k]["reference_noise"]) for k in SCENES}
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    return args


# ---------------------------------------------------------------------------------------------
# The machine


def cpu_busy(seconds=2.0):
    """Fraction of all CPUs busy over `seconds` (from /proc/stat), or None where unreadable."""
    def sample():
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
        idle = v[3] + v[4]  # idle + iowait
        return sum(v[:8]) - idle, sum(v[:8])
    try:
        b0, t0 = sample()
        time.sleep(seconds)
        b1, t1 = sample()
    except (OSError, ValueError, IndexError):
        return None
    return (b1 - b0) / max(1, t1 - t0)


def wait_quiet(args):
    """Waits (up to --quiet-wait-max) until the CPUs are less than --quiet-below busy; returns
    the last busy fraction measured and the seconds waited."""
    busy = cpu_busy(1.0)
    if args.quiet_below <= 0 or busy is None:
        return busy, 0.0
    t0 = time.time()
    said = False
    while busy >= args.quiet_below and time.time() - t0 < args.quiet_wait_max:
        if not said:
            log(f"waiting for a quiet machine: CPUs {100 * busy:.0f} % busy (≥ {100 * args.quiet_below:.0f} %)")
            said = True
        time.sleep(8.0)
        busy = cpu_busy(2.0)
    return busy, time.time() - t0


def loadavg():
    return [round(x, 2) for x in os.getloadavg()]


def machine():
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpus": os.cpu_count(), "cpu": cpu, "machine": platform.machine(), "python": platform.python_version(),
            "loadavg_start": loadavg()}


def git_describe():
    try:
        rev = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], check=True,
                             capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                               check=True, capture_output=True, text=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def children_cpu():
    """User + system CPU seconds of the finished child processes."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# ---------------------------------------------------------------------------------------------
# The metric: caustic compare


def compare(caustic, image, reference, scene):
    """`caustic compare IMAGE REF [--scene XML] --json` (`scene` None: every pixel)."""
    cmd = [str(caustic), "compare", str(image), str(reference), "--json"]
    if scene is not None:
        cmd += ["--scene", str(scene)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def corrected(e, sigma):
    """Error against the true image: the reference's own noise removed in quadrature (the
    image's error and the reference's noise are independent, so their squares add)."""
    return math.sqrt(max(0.0, e * e - sigma * sigma))


def metrics(c, sigma):
    return {
        "relative_rmse": c["relative_rmse"],
        "relative_rmse_corrected": corrected(c["relative_rmse"], sigma["relative_rmse"]),
        "energy_rel_rmse": c["energy_rel_rmse"],
        "energy_rel_rmse_corrected": corrected(c["energy_rel_rmse"], sigma["energy_rel_rmse"]),
        "mean_ratio": c["mean_ratio"],
        "pixels": c["pixels"],
    }


# ---------------------------------------------------------------------------------------------
# References
#
# A reference is two halves: the means of its even and of its odd passes (independent images
# of the same expectation), each with its pass count. It is made of blocks: passes imported from
# a long render elsewhere (seeds 0..k-1) and passes this script added (seeds from
# REFERENCE_EXTRA_SEED on). The full image is the passes' mean; its own noise in a metric is
# that metric between the halves times sqrt(na nb) / (na + nb) (for na = nb: a half.)


def cache_key(xml, mi, dr, variant, integrator):
    h = hashlib.sha256(xml.read_bytes())
    h.update(f"\0mitsuba {mi.__version__}\0drjit {dr.__version__}\0{variant}\0{integrator}".encode())
    return h.hexdigest()[:16]


def write_exr(mi, np, array, path):
    tmp = path.with_name(path.name + ".tmp.exr")
    mi.Bitmap(np.ascontiguousarray(array, dtype=np.float32), mi.Bitmap.PixelFormat.RGB).write(str(tmp))
    os.replace(tmp, path)


def read_imported(directory, xml_rel, shape, np):
    """A consistent snapshot of a long render in `directory` (see --reference-dir), or None while
    it is being written. Its writer rewrites ref.exr, half_a.npy, half_b.npy and then meta.json
    every few minutes, so a snapshot is taken only when meta.json is the newest of them and did
    not change while the halves were read."""
    meta_path = directory / "meta.json"
    for _ in range(10):
        try:
            m0 = meta_path.stat().st_mtime
            meta = json.loads(meta_path.read_text())
            halves = [directory / "half_a.npy", directory / "half_b.npy"]
            if any(h.stat().st_mtime > m0 + 1e-6 for h in halves):
                raise ValueError("halves newer than meta.json: being written")
            a, b = (np.load(h).astype(np.float64) for h in halves)
            if meta_path.stat().st_mtime != m0 or any(h.stat().st_mtime > m0 + 1e-6 for h in halves):
                raise ValueError("rewritten while read")
        except (OSError, ValueError) as e:
            log(f"reference {directory}: {e}; retrying in 5 s")
            time.sleep(5)
            continue
        if meta.get("scene") != xml_rel or meta.get("integrator") not in ("scene", None):
            raise SystemExit(f"peer: {directory}/meta.json is of scene {meta.get('scene')!r} rendered with "
                             f"{meta.get('integrator')!r}, not of {xml_rel} with its own integrator")
        if a.shape != shape or b.shape != shape or not (np.isfinite(a).all() and np.isfinite(b).all()):
            raise SystemExit(f"peer: {directory}: halves of shape {a.shape}/{b.shape}, expected {shape}, finite")
        k = int(meta["passes"])
        return {"a": a, "b": b, "na": (k + 1) // 2, "nb": k // 2, "passes": k, "pass_spp": int(meta["pass_spp"]),
                "seconds": float(meta["seconds"]), "seeds": f"0..{k - 1}", "source": str(directory),
                "mtime": m0}
    raise SystemExit(f"peer: {directory}: no consistent snapshot after 10 tries")


class Reference:
    """One scene's reference in the cache: blocks of passes, their halves, the EXRs compared with."""

    def __init__(self, folder, np):
        self.folder, self.np = folder, np
        self.meta_path = folder / "reference.json"
        self.blocks = {}
        if self.meta_path.exists():
            meta = json.loads(self.meta_path.read_text())
            for name, info in meta["blocks"].items():
                a = np.load(folder / info["half_a"]).astype(np.float64)
                b = np.load(folder / info["half_b"]).astype(np.float64)
                self.blocks[name] = {**info, "a": a, "b": b}

    def save(self, mi, extra):
        np = self.np
        self.folder.mkdir(parents=True, exist_ok=True)
        blocks = {}
        for name, blk in self.blocks.items():
            info = {k: v for k, v in blk.items() if k not in ("a", "b")}
            info["half_a"], info["half_b"] = f"{name}-a.npy", f"{name}-b.npy"
            for key, file in (("a", info["half_a"]), ("b", info["half_b"])):
                tmp = self.folder / (file + ".tmp.npy")
                np.save(tmp, blk[key].astype(np.float32))
                os.replace(tmp, self.folder / file)
            blocks[name] = info
        a, b, full = self.halves()
        for img, file in ((a, "half_a.exr"), (b, "half_b.exr"), (full, "ref.exr")):
            write_exr(mi, np, img, self.folder / file)
        meta = {**extra, "blocks": blocks, **self.summary(),
                "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}
        tmp = self.folder / "reference.tmp.json"
        tmp.write_text(json.dumps(meta, indent=2) + "\n")
        os.replace(tmp, self.meta_path)  # last: a JSON means the files it names are complete

    def counts(self):
        na = sum(b["na"] for b in self.blocks.values())
        nb = sum(b["nb"] for b in self.blocks.values())
        return na, nb

    def halves(self):
        na, nb = self.counts()
        a = sum(b["a"] * b["na"] for b in self.blocks.values()) / max(na, 1)
        b = sum(b["b"] * b["nb"] for b in self.blocks.values()) / max(nb, 1)
        return a, b, (a * na + b * nb) / max(na + nb, 1)

    def summary(self):
        na, nb = self.counts()
        spp = sum((b["na"] + b["nb"]) * b["pass_spp"] for b in self.blocks.values())
        return {"passes": na + nb, "passes_a": na, "passes_b": nb, "spp": spp,
                "seconds": round(sum(b["seconds"] for b in self.blocks.values()), 1)}

    def noise(self, keep):
        """The full image's own noise in the headline metric over the pixels `keep`, from the
        halves (numpy; the figures reported come from `caustic compare`)."""
        np = self.np
        na, nb = self.counts()
        if na == 0 or nb == 0:
            return math.inf
        a, b, full = self.halves()
        d2 = ((a - b) ** 2)[keep].mean()
        mean = full[keep].mean()
        return float(np.sqrt(d2) / mean * math.sqrt(na * nb) / (na + nb)) if mean > 0 else math.inf


def load_scene(mi, spec, integrator, **params):
    """The scene with its `defines` (and `params`), checked to render with `integrator`."""
    scene = mi.load_file(str(REPO / spec["xml"]), **spec["defines"], **params)
    kind = {"ptracer": "ParticleTracer", "path": "PathIntegrator"}[integrator]
    if kind not in str(scene.integrator()) and kind not in type(scene.integrator()).__name__:
        raise SystemExit(f"peer: {spec['xml']} renders with {scene.integrator()}, not Mitsuba's {integrator}")
    return scene


def prepare_reference(mi, dr, np, args, name, spec, variant):
    """The scene's reference: imported, cached and extended as the options ask; its files and its
    own noise (from `caustic compare` of its halves)."""
    xml = REPO / spec["xml"]
    integrator = spec["reference_integrator"]
    folder = args.cache_dir / cache_key(xml, mi, dr, variant, integrator)
    ref = Reference(folder, np)
    scene = load_scene(mi, spec, integrator, spp=args.reference_pass_spp)
    width, height = [int(v) for v in scene.sensors()[0].film().size()]
    if spec["mask"] == "specular":
        sys.path.insert(0, str(REPO / "tests/reference"))
        import render_references as rr
        keep = ~rr.specular_mask(mi, scene)
    else:
        keep = np.ones((height, width), dtype=bool)
    keep3 = np.repeat(keep[..., None], 3, axis=-1)
    extra = {"scene": spec["xml"], "integrator": integrator, "mitsuba_version": mi.__version__,
             "drjit_version": dr.__version__, "variant": variant, "width": width, "height": height,
             "libllvm": os.environ.get("DRJIT_LIBLLVM_PATH") if variant.startswith("llvm") else None}
    changed = False
    source = args.reference_dir.get(name)
    if source is not None:
        old = ref.blocks.get("imported")
        snap = read_imported(source, spec["xml"], (height, width, 3), np)
        if old is None or snap["passes"] > old["passes"]:
            log(f"{name}: importing the reference {source} ({snap['passes']} passes of {snap['pass_spp']} spp, "
                f"{snap['seconds']:.0f} s)")
            ref.blocks["imported"] = {k: v for k, v in snap.items()}
            changed = True
    noise = ref.noise(keep3)
    budget, want = args.reference_seconds[name], args.reference_noise[name]
    if noise > want and budget > 0:
        log(f"{name}: reference noise {100 * noise:.2f} % > {100 * want:.2f} %: adding {integrator} passes of "
            f"{args.reference_pass_spp} spp for at most {budget:.0f} s (cache {folder})")
        own = ref.blocks.setdefault("own", {"a": np.zeros((height, width, 3)), "b": np.zeros((height, width, 3)),
                                            "na": 0, "nb": 0, "passes": 0, "pass_spp": args.reference_pass_spp,
                                            "seconds": 0.0, "first_seed": REFERENCE_EXTRA_SEED})
        if own["pass_spp"] != args.reference_pass_spp:
            raise SystemExit(f"peer: {folder}: its own passes have {own['pass_spp']} spp, not "
                             f"--reference-pass-spp {args.reference_pass_spp}")
        t0, last_save, pair = time.time(), time.time(), 0.0
        while True:
            tp = time.time()
            for half in ("a", "b"):  # in pairs, so the halves stay equal
                seed = own["first_seed"] + own["passes"]
                img = np.array(mi.render(scene, seed=seed, spp=args.reference_pass_spp), dtype=np.float64)[..., :3]
                n = own["n" + half]
                own[half] = (own[half] * n + img) / (n + 1)
                own["n" + half] = n + 1
                own["passes"] += 1
            pair = time.time() - tp
            own["seconds"] += pair
            own["seeds"] = f"{own['first_seed']}..{own['first_seed'] + own['passes'] - 1}"
            changed = True
            noise = ref.noise(keep3)
            elapsed = time.time() - t0
            if time.time() - last_save > 300:
                ref.save(mi, extra)
                last_save = time.time()
                log(f"{name}: reference {ref.summary()['spp']} spp, noise {100 * noise:.2f} %, {elapsed:.0f} s")
            if noise <= want or elapsed + pair > budget:
                break
    if changed or not (folder / "ref.exr").exists():
        ref.save(mi, extra)
    s = ref.summary()
    paths = {k: folder / f for k, f in (("full", "ref.exr"), ("half_a", "half_a.exr"), ("half_b", "half_b.exr"))}
    na, nb = ref.counts()
    halves = compare(args.caustic, paths["half_a"], paths["half_b"], xml if spec["mask"] == "specular" else None)
    factor = math.sqrt(na * nb) / (na + nb)
    sigma = {"relative_rmse": halves["relative_rmse"] * factor, "energy_rel_rmse": halves["energy_rel_rmse"] * factor,
             "halves_mean_ratio": halves["mean_ratio"], "pixels": halves["pixels"]}
    blocks = {k: {kk: vv for kk, vv in v.items() if kk not in ("a", "b")} for k, v in ref.blocks.items()}
    log(f"{name}: reference {s['spp']} spp ({s['passes']} passes, {s['seconds']:.0f} s of rendering), own noise "
        f"{100 * sigma['relative_rmse']:.2f} % relative RMSE over {sigma['pixels']} pixels")
    return {**extra, **s, "blocks": blocks, "path": str(paths["full"]), "folder": str(folder), "noise": sigma}


# ---------------------------------------------------------------------------------------------
# Ladders


def predict(done, x):
    """Seconds for ladder value x from the points done so far: a line through the last two."""
    if not done:
        return 0.0
    if len(done) == 1:
        (x1, t1), = done
        return t1 * x / x1
    (x1, t1), (x2, t2) = done[-2:]
    slope = (t2 - t1) / (x2 - x1)
    return t2 + slope * (x - x2) if slope > 0 else t2 * x / x2


def timed_runs(args, run):
    """Runs `run()` (returning wall, cpu, extra) up to --repeats times, waiting for a quiet machine
    before each; the first run's `extra` is kept."""
    walls, cpus, busy, waited, load, first = [], [], [], [], [], None
    for r in range(args.repeats):
        b, w = wait_quiet(args)
        busy.append(b)
        waited.append(round(w, 1))
        load.append(os.getloadavg()[0])
        wall, cpu, extra = run(r)
        walls.append(wall)
        cpus.append(cpu)
        if r == 0:
            first = extra
            if args.repeat_under > 0 and wall > args.repeat_under:
                break
    sec, cpu = statistics.median(walls), statistics.median(cpus)
    return {"seconds": sec, "times": walls, "cpu_seconds": cpu, "cpu_times": cpus,
            "cpu_busy_before": busy, "waited_seconds": waited, "loadavg_1min": load,
            # CPU time over wall time and cores: 1 when the renderer had every core to itself.
            "utilisation": cpu / (sec * (os.cpu_count() or 1)) if sec > 0 else None}, first


def stop_after(p, args):
    return p["relative_rmse_corrected"] < args.stop_fraction * min(TARGETS)


def ladder(args, budgets, unit, first_seed, point):
    """The points of a ladder of `budgets` (spp or passes, `unit` in messages), the i-th measured
    by `point(budget, first_seed + i)`; it stops before a point predicted to take more than
    --max-point-seconds and after one whose corrected error is small enough. Returns the points
    and why it stopped early (None if it did not)."""
    points, done = [], []
    for i, budget in enumerate(budgets):
        guess = predict(done, budget)
        if guess > args.max_point_seconds:
            return points, f"{budget} {unit} predicted {guess:.0f} s > --max-point-seconds {args.max_point_seconds:g}"
        p = point(budget, first_seed + i)
        done.append((budget, p["seconds"]))
        points.append(p)
        if stop_after(p, args):
            return points, f"after {budget} {unit}: corrected error below {args.stop_fraction:g} × the smallest target"
    return points, None


def mitsuba_ladder(mi, dr, np, args, spec, ref, work, sigma, first_index=0):
    xml = REPO / spec["xml"]
    scene = load_scene(mi, spec, spec["mitsuba_integrator"])
    mask_scene = xml if spec["mask"] == "specular" else None

    def render(spp, seed):
        t0, c0 = time.perf_counter(), time.process_time()  # process CPU time: every thread
        img = mi.render(scene, seed=seed, spp=spp)  # the render and the film's develop
        dr.eval(img)
        dr.sync_thread()
        return img, time.perf_counter() - t0, time.process_time() - c0

    # Warm-up: the first call JIT-compiles the kernels; no timed call includes that.
    _, warmup, _ = render(args.mitsuba_spp[0], WARMUP_SEED)
    log(f"mitsuba {spec['mitsuba_integrator']} warm-up render ({args.mitsuba_spp[0]} spp, JIT compile): {warmup:.2f} s")

    def point(spp, seed):
        exr = work / f"mitsuba-{spp}spp.exr"

        def run(r):
            img, t, cpu = render(spp, seed)
            if r == 0:
                write_exr(mi, np, np.array(img, dtype=np.float32)[..., :3], exr)
            return t, cpu, None

        timing, _ = timed_runs(args, run)
        p = {"spp": spp, "seed": seed, **timing, **metrics(compare(args.caustic, exr, ref, mask_scene), sigma)}
        log(f"mitsuba {spp:5d} spp: {p['seconds']:7.2f} s (CPU {p['cpu_seconds']:.2f} s)  relative RMSE "
            f"{100 * p['relative_rmse']:.2f} % (corrected {100 * p['relative_rmse_corrected']:.2f} %)")
        return p

    points, stopped = ladder(args, args.mitsuba_spp, "spp", MITSUBA_LADDER_SEED + first_index, point)
    return {"integrator": spec["mitsuba_integrator"], "warmup_seconds": warmup, "points": points, "stopped": stopped}


def caustic_ladder(args, spec, ref, work, sigma, first_index=0):
    xml = REPO / spec["xml"]
    mask_scene = xml if spec["mask"] == "specular" else None
    # Warm-up: page in the binary and the scene's files, so the first timed process does not pay.
    defines = [x for k, v in spec["defines"].items() for x in ("-D", f"{k}={v}")]
    subprocess.run([str(args.caustic), "render", str(xml), "-o", str(work / "warmup.exr"), "--passes", "1",
                    "--json", *defines, *args.caustic_arg], check=True, capture_output=True)

    def point(passes, seed):
        exr = work / f"caustic-{passes}passes.exr"

        def run(r):
            out = exr if r == 0 else work / "caustic-repeat.exr"
            cmd = [str(args.caustic), "render", str(xml), "-o", str(out), "--passes", str(passes),
                   "--seed", str(seed), "--json", *defines, *args.caustic_arg]
            t0, c0 = time.perf_counter(), children_cpu()
            res = subprocess.run(cmd, check=True, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            return wall, children_cpu() - c0, json.loads(res.stdout)

        timing, summary = timed_runs(args, run)
        stats = summary["stats"]
        p = {"passes": passes, "seed": seed, **timing,
             "render_total_seconds": summary["times"]["total_ms"] / 1000,
             "pass_mean_seconds": summary["times"]["pass_mean_ms"] / 1000,
             "error_estimate": summary.get("error_estimate"),
             "initial_radius": stats.get("initial_radius"), "radius": summary.get("radius"),
             "photons_emitted": stats.get("photons_emitted"), "photons_stored": stats.get("photons_stored"),
             **metrics(compare(args.caustic, exr, ref, mask_scene), sigma)}
        est = p["error_estimate"]
        log(f"caustic {passes:5d} passes: {p['seconds']:7.2f} s (CPU {p['cpu_seconds']:.2f} s)  relative RMSE "
            f"{100 * p['relative_rmse']:.2f} % (corrected {100 * p['relative_rmse_corrected']:.2f} %; "
            f"its estimate {'—' if est is None else f'{100 * est:.2f} %'})")
        return p

    points, stopped = ladder(args, args.caustic_passes, "passes", CAUSTIC_LADDER_SEED + first_index, point)
    return {"args": args.caustic_arg, "points": points, "stopped": stopped}


# ---------------------------------------------------------------------------------------------
# Time to a target


def series_time(points, key, target, clock):
    """Seconds to reach `target` on metric `key`, on `clock` ("seconds": wall, or "cpu_seconds"),
    along one ladder: its Pareto front (points by time, each with a lower error than every faster
    one) and log-log interpolation between the last front point above the target and the first at
    or below it. None if no point reaches it; an upper bound if the fastest point already does."""
    pts = sorted((p for p in points if p.get(clock) is not None), key=lambda p: p[clock])
    front, best = [], math.inf
    for p in pts:
        if p[key] < best:
            front.append(p)
            best = p[key]
    hit = next((i for i, p in enumerate(front) if p[key] <= target), None)
    if hit is None:
        return None
    b = front[hit]
    if hit == 0:
        return {"seconds": b[clock], "how": "upper bound: the fastest point reaches it", "upper_bound": True,
                "between": [describe(b)]}
    a = front[hit - 1]
    ea, eb = a[key], max(b[key], 1e-9)
    f = (math.log(target) - math.log(ea)) / (math.log(eb) - math.log(ea))
    t = math.exp(math.log(a[clock]) + f * (math.log(b[clock]) - math.log(a[clock])))
    return {"seconds": t, "how": "interpolated", "upper_bound": False, "between": [describe(a), describe(b)]}


def time_to_target(points, key, target, clock, unbiased):
    if not points:
        return {"reached": False}
    r = series_time(points, key, target, clock)
    if r is not None:
        return {**r, "reached": True, "extrapolated": False}
    longest = max(points, key=lambda p: p[clock])
    out = {"reached": False, "best_error": min(p[key] for p in points), "longest_seconds": longest[clock],
           "longest_error": longest[key], "longest_point": describe(longest)}
    if unbiased and longest[key] > 0:
        # An unbiased estimator's error falls as 1/sqrt(t): from its longest run.
        out.update(reached=True, extrapolated=True, upper_bound=False,
                   seconds=longest[clock] * (longest[key] / target) ** 2,
                   how=f"extrapolated as 1/√t from {describe(longest)} ({100 * longest[key]:.2f} % "
                       f"at {longest[clock]:.1f} s)", between=[describe(longest)])
    return out


def describe(p):
    return f"{p['passes']} passes" if "passes" in p else f"{p['spp']} spp"


def ratio(m, c):
    """Mitsuba time / caustic time, and whether it is a bound."""
    if m.get("reached") and c.get("reached"):
        bound = None
        if c.get("upper_bound"):
            bound = "lower"  # caustic needs at most its time: the ratio is at least this
        return {"value": m["seconds"] / c["seconds"], "bound": bound}
    if c.get("reached") and "longest_seconds" in m:
        return {"value": m["longest_seconds"] / c["seconds"], "bound": "lower"}
    if m.get("reached") and "longest_seconds" in c:
        return {"value": m["seconds"] / c["longest_seconds"], "bound": "upper"}
    return {"value": None, "bound": None}


CLOCKS = {
    ("relative_rmse_corrected", "seconds"): "relative RMSE corrected for the reference's noise, wall clock (primary)",
    ("relative_rmse", "seconds"): "relative RMSE as measured (reference noise included), wall clock",
    ("relative_rmse_corrected", "cpu_seconds"):
        "relative RMSE corrected, CPU time (user + system, all threads; less sensitive to other load)",
}


def targets(sres):
    spec = SCENES[sres["name"]]
    out = []
    for (key, clock) in CLOCKS:
        rows = []
        for target in TARGETS:
            tm = time_to_target(sres["mitsuba"]["points"], key, target, clock, spec["unbiased"])
            tc = time_to_target(sres["caustic"]["points"], key, target, clock, False)
            q = ratio(tm, tc)
            need = spec["required"].get(target)
            verdict = None
            if need is not None and q["value"] is not None:
                if q["value"] >= need:
                    verdict = "met" if q["bound"] != "upper" else "unknown"
                else:
                    verdict = "missed" if q["bound"] != "lower" else "unknown"
            rows.append({"target": target, "mitsuba": tm, "caustic": tc, "ratio": q, "required": need,
                         "verdict": verdict})
        out.append({"metric": key, "clock": clock, "rows": rows})
    return out


# ---------------------------------------------------------------------------------------------
# Report


def pct(x):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.2f} %"


def secs(x):
    return "—" if x is None else f"{x:.2f}"


def fmt_time(r):
    if not r.get("reached"):
        if "best_error" not in r:
            return "not measured"
        return f"not reached (best {pct(r['best_error'])}; longest run {r['longest_seconds']:.1f} s)"
    s = f"{'≤ ' if r.get('upper_bound') else ''}{r['seconds']:.2f} s"
    if r.get("extrapolated"):
        return s + f" ({r['how']})"
    if r.get("between") and len(r["between"]) == 2:
        s += f" ({r['between'][0]} → {r['between'][1]})"
    return s


def fmt_ratio(q):
    if q["value"] is None:
        return "—"
    return {"lower": "≥ ", "upper": "≤ ", None: ""}[q["bound"]] + f"{q['value']:.2f}×"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def report_scene(s):
    spec = SCENES[s["name"]]
    ref, m, c = s["reference"], s["mitsuba"], s["caustic"]
    out = [f"## {s['name']}: {spec['title']} ({s['xml']}, {ref['width']}×{ref['height']})\n"]
    n = ref["noise"]
    blocks = "; ".join(f"{k}: {v['passes']} passes of {v['pass_spp']} spp, seeds {v.get('seeds')}"
                       + (f", from {v['source']}" if "source" in v else "") for k, v in ref["blocks"].items())
    mask = ("the pixels whose camera rays do not meet glass or a mirror first (`caustic compare --scene`)"
            if spec["mask"] == "specular" else "every pixel")
    out.append(f"Reference: Mitsuba `{ref['integrator']}`, {ref['spp']} spp ({blocks}); {ref['seconds']:.0f} s of "
               f"rendering. Compared over {mask}: {n['pixels']} pixels. Its own noise (from its halves): relative "
               f"RMSE {pct(n['relative_rmse'])} (energy-weighted {pct(n['energy_rel_rmse'])}). Corrected error = "
               f"sqrt(max(0, e² − {pct(n['relative_rmse'])}²)).\n")
    out.append(f"Load average (1, 5, 15 min) at the start of the scene's ladders: {s['loadavg_start']}, at the end: "
               f"{s['loadavg_end']}.\n")
    out.append(f"### Mitsuba `{m['integrator']}` ladder (in-process render calls; warm-up {m['warmup_seconds']:.2f} s "
               "not counted)\n")
    out.append(table(["spp", "wall s", "CPU s", "CPU / (wall × cores)", "relative RMSE", "corrected",
                      "energy-weighted (corrected)", "mean ratio"],
                     [[p["spp"], f"{p['seconds']:.2f}", secs(p["cpu_seconds"]), f"{p['utilisation']:.2f}",
                       pct(p["relative_rmse"]), pct(p["relative_rmse_corrected"]),
                       pct(p["energy_rel_rmse_corrected"]), f"{p['mean_ratio']:.4f}"] for p in m["points"]]))
    if m["stopped"]:
        out.append(f"\nstopped: {m['stopped']}")
    extra = f" with `{' '.join(c['args'])}`" if c.get("args") else ""
    out.append(f"\n### caustic ladder (`caustic render XML --passes N`{extra}; wall clock of the process)\n")
    out.append(table(["passes", "wall s", "render total s", "CPU s", "CPU / (wall × cores)", "relative RMSE",
                      "corrected", "its error estimate", "energy-weighted (corrected)", "mean ratio", "last radius"],
                     [[p["passes"], f"{p['seconds']:.2f}", f"{p['render_total_seconds']:.2f}", secs(p["cpu_seconds"]),
                       f"{p['utilisation']:.2f}", pct(p["relative_rmse"]), pct(p["relative_rmse_corrected"]),
                       pct(p["error_estimate"]), pct(p["energy_rel_rmse_corrected"]), f"{p['mean_ratio']:.4f}",
                       f"{p['radius']:.4g}" if p.get("radius") else "—"] for p in c["points"]]))
    if c["stopped"]:
        out.append(f"\nstopped: {c['stopped']}")
    slopes = fit_slopes(c["points"])
    if slopes:
        out.append(f"\ncaustic's corrected error against its wall time, log-log slope: {slopes}")
    for tab in s["targets"]:
        out.append(f"\n### Time to target: {CLOCKS[(tab['metric'], tab['clock'])]}\n")
        rows = []
        for t in tab["rows"]:
            need = "—" if t["required"] is None else f"≥ {t['required']:g}×: {t['verdict']}"
            rows.append([pct(t["target"]), fmt_time(t["mitsuba"]), fmt_time(t["caustic"]), fmt_ratio(t["ratio"]),
                         need])
        out.append(table(["target", f"Mitsuba {m['integrator']}", "caustic", "Mitsuba / caustic", "issue 8 asks"],
                         rows))
    return "\n".join(out)


def fit_slopes(points):
    """Log-log slopes of the corrected error against wall time, between consecutive points."""
    pts = [p for p in points if p["relative_rmse_corrected"] > 0]
    return " ".join(f"{math.log(b['relative_rmse_corrected'] / a['relative_rmse_corrected']) / math.log(b['seconds'] / a['seconds']):.2f}"
                    for a, b in zip(pts, pts[1:]) if b["seconds"] > a["seconds"])


def report(res):
    mc = res["machine"]
    out = [f"# Peer comparison: caustic (progressive) against Mitsuba 3\n",
           f"Machine: {mc['cpus']} CPUs ({mc['cpu']}); load average {mc['loadavg_start']} at the start, "
           f"{mc.get('loadavg_end')} at the end. caustic {res['git']}; Mitsuba {res['mitsuba_version']} "
           f"{res['variant']}. Command: `{res['command']}`. Times: medians of up to {res['repeats']} runs (one for "
           f"runs over {res['repeat_under']:g} s).\n"]
    for s in res["scenes"].values():
        out.append(report_scene(s))
        out.append("")
    out.append("Times to a target are log-log interpolated between the two ladder points named (≤: the ladder's "
               "fastest point already reaches it); an unbiased Mitsuba integrator's time beyond its longest run is "
               "extrapolated as 1/√t from that run. Ratios with ≥ or ≤ are bounds.")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Plot


def plot_scene(s, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spec = SCENES[s["name"]]
    ref = s["reference"]
    fig, ax = plt.subplots(figsize=(7.5, 5.2), dpi=130)
    colours = {"mitsuba": "tab:blue", "caustic": "tab:red"}
    labels = {"mitsuba": f"Mitsuba 3 {s['mitsuba']['integrator']} (spp ladder)",
              "caustic": "caustic progressive (passes ladder)"}
    for who in ("mitsuba", "caustic"):
        pts = sorted(s[who]["points"], key=lambda p: p["seconds"])
        if not pts:
            continue
        t = [p["seconds"] for p in pts]
        ax.plot(t, [p["relative_rmse_corrected"] for p in pts], "o-", color=colours[who], lw=1.8, ms=4,
                label=labels[who] + ", corrected")
        ax.plot(t, [p["relative_rmse"] for p in pts], "--", color=colours[who], lw=1, alpha=0.6,
                label=labels[who] + ", as measured")
        if who == "mitsuba" and spec["unbiased"]:
            last = pts[-1]
            lo = min(TARGETS)
            if last["relative_rmse_corrected"] > lo:
                t_end = last["seconds"] * (last["relative_rmse_corrected"] / lo) ** 2
                ax.plot([last["seconds"], t_end], [last["relative_rmse_corrected"], lo], ":", color=colours[who],
                        lw=1.5, label="Mitsuba extrapolated as 1/√t")
    for target in TARGETS:
        ax.axhline(target, color="0.6", lw=0.8, ls=":")
        ax.text(1.0, target, f"{100 * target:g} % ", transform=ax.get_yaxis_transform(),
                va="bottom", ha="right", fontsize=8, color="0.4")
    ax.axhline(ref["noise"]["relative_rmse"], color="0.3", lw=0.8, ls="-.",
               label=f"reference's own noise ({100 * ref['noise']['relative_rmse']:.2f} %)")
    for row in next(t for t in s["targets"] if (t["metric"], t["clock"]) == ("relative_rmse_corrected", "seconds"))["rows"]:
        for who in ("mitsuba", "caustic"):
            r = row[who]
            if r.get("reached"):
                ax.plot([r["seconds"]], [row["target"]], "o" if r.get("extrapolated") else "x", ms=8, mew=2,
                        color=colours[who], mfc="none")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall-clock seconds (2 cores)")
    ax.set_ylabel("relative RMSE  sqrt(mean((a − b)²)) / mean(b)")
    ax.set_title(f"{spec['title']}\n{s['xml']}, {ref['width']}×{ref['height']}; reference Mitsuba "
                 f"{ref['integrator']} {ref['spp']} spp", fontsize=9)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="upper right")
    fig.text(0.99, 0.005, f"load average at the start {s['loadavg_start'][0]:.2f}, at the end {s['loadavg_end'][0]:.2f}; "
             f"× = time to a target (○ extrapolated)", ha="right", va="bottom", fontsize=6.5, color="0.4")
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)
    log(f"wrote {path}")


# ---------------------------------------------------------------------------------------------


def finish(res, args):
    for s in res["scenes"].values():
        s["targets"] = targets(s)
    print(report(res))
    if args.plots:
        args.plots.mkdir(parents=True, exist_ok=True)
        for s in res["scenes"].values():
            plot_scene(s, args.plots / SCENES[s["name"]]["plot"])
    if args.json_out:
        args.json_out.write_text(json.dumps(res, indent=2) + "\n")
        log(f"wrote {args.json_out}")


def extend(mi, dr, np, args):
    """`--extend FILE`: more points on a saved run's ladders (the ladder's own code and seeds)."""
    res = json.loads(args.extend.read_text())
    with tempfile.TemporaryDirectory(prefix="caustic-peer-") as tmp:
        for name in args.scenes:
            s, spec = res["scenes"][name], SCENES[name]
            work = (args.keep_images / name) if args.keep_images else pathlib.Path(tmp) / name
            work.mkdir(parents=True, exist_ok=True)
            ref = s["reference"]
            for which in ("mitsuba", "caustic"):
                if ("mitsuba_spp" if which == "mitsuba" else "caustic_passes") not in args.given:
                    continue
                first, load = len(s[which]["points"]), loadavg()
                if which == "mitsuba":
                    more = mitsuba_ladder(mi, dr, np, args, spec, ref["path"], work, ref["noise"], first)
                else:
                    more = caustic_ladder(args, spec, ref["path"], work, ref["noise"], first)
                when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
                for p in more["points"]:
                    p["appended"] = {"date_utc": when, "loadavg_start": load, "loadavg_end": loadavg(),
                                     "command": "bench/peer/run.sh " + " ".join(args.argv)}
                s[which]["points"] += more["points"]
                s[which]["stopped"] = f"{s[which]['stopped']}; then extended: {more['stopped'] or 'all given points'}"
    res.setdefault("extended", []).append("bench/peer/run.sh " + " ".join(args.argv))
    args.json_out = args.json_out or args.extend
    finish(res, args)
    return 0


def main(argv):
    args = parse_args(argv)
    args.argv = argv
    if args.from_json:
        res = json.loads(args.from_json.read_text())
        finish(res, args)
        return 0
    try:
        import mitsuba as mi
        import drjit as dr
        import numpy as np
    except ImportError as e:
        print(f"peer: skipped: Mitsuba 3 is not available in this Python ({e})", file=sys.stderr)
        return 0
    if not args.caustic.exists():
        print(f"peer: {args.caustic} not found (run bench/peer/run.sh, which builds it)", file=sys.stderr)
        return 2
    variant = args.variant
    try:
        mi.set_variant(variant)
    except Exception as e:  # no usable libLLVM: the (much slower) scalar variant
        log(f"variant {variant} unavailable ({e}); falling back to scalar_rgb")
        variant = "scalar_rgb"
        mi.set_variant(variant)
    if not variant.startswith("llvm"):
        log(f"warning: variant {variant}: Mitsuba's times are not representative of its llvm integrators")

    if args.extend:
        return extend(mi, dr, np, args)
    started = time.time()
    res = {"command": "bench/peer/run.sh " + " ".join(argv), "machine": machine(), "repeats": args.repeats,
           "repeat_under": args.repeat_under, "quiet_below": args.quiet_below, "git": git_describe(),
           "mitsuba_version": mi.__version__, "variant": variant, "caustic_binary": str(args.caustic),
           "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
           "quick": args.quick, "primary_metric": "relative_rmse_corrected", "scenes": {}}
    refs = {name: prepare_reference(mi, dr, np, args, name, SCENES[name], variant) for name in args.scenes}
    if args.reference_only:
        return 0
    with tempfile.TemporaryDirectory(prefix="caustic-peer-") as tmp:
        for name in args.scenes:
            spec = SCENES[name]
            work = (args.keep_images / name) if args.keep_images else pathlib.Path(tmp) / name
            work.mkdir(parents=True, exist_ok=True)
            ref = refs[name]
            sres = {"name": name, "xml": spec["xml"], "reference": ref, "loadavg_start": loadavg()}
            sres["mitsuba"] = mitsuba_ladder(mi, dr, np, args, spec, ref["path"], work, ref["noise"])
            sres["caustic"] = caustic_ladder(args, spec, ref["path"], work, ref["noise"])
            sres["loadavg_end"] = loadavg()
            res["scenes"][name] = sres
    res["machine"]["loadavg_end"] = loadavg()
    res["seconds"] = round(time.time() - started, 1)
    finish(res, args)
    print(f"\n(whole run: {res['seconds']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
