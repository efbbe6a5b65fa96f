"""knurl vs Mesa llvmpipe on the workloads of shared/bench-spec.md.

For every scene x technique x thread count, runs `knurl bench` and `knurl_peer` (LP_NUM_THREADS=N)
alternately for --rounds rounds (the order flips every round, so neither renderer always runs on a
machine just warmed or just loaded by the other), takes the median of the per-run medians for each,
compares their last frames with `knurl diff --json` (PSNR), prints a markdown table and writes it to
bench/RESULTS.md with the CPU, date and driver. A renderer that fails on a workload reads "n/a" there;
the other columns still fill in. With sphere D selected it also times knurl's adaptive dicing
(--dice-rates) against llvmpipe's uniform D, alternately, and measures every sphere D frame
against the exact ray-marched image of the displaced surface (`knurl reference`). Standard library
only.
"""

import argparse
import datetime
import json
import os
import platform
import shlex
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = ["wall", "sphere"]
TECHNIQUES = ["T", "N", "P", "S", "R", "D"]
KNURL_TECHNIQUE = {"T": "texture", "N": "normal", "P": "parallax-limited", "S": "pom",
                   "R": "relief", "D": "displacement"}
PSNR_THRESHOLD_DB = 35.0
RUN_TIMEOUT_S = 900  # sphere D is ~36 frames of ~0.6 s on llvmpipe; a hung driver must not hang the run
# bench-spec.md 4.2, 4.3 and the primitive counts of section 5: (primitives, coverage) of the llvmpipe frame.
SPEC_FRAME = {("wall", False): (2, 0.6339), ("wall", True): (8192, 0.6673),
              ("sphere", False): (16128, 0.1099), ("sphere", True): (6193152, 0.1252)}


def log(message):
    print(message, file=sys.stderr, flush=True)


def csv_list(allowed, cast=str):
    def parse(text):
        items = [cast(item.strip()) for item in text.split(",") if item.strip()]
        bad = [item for item in items if allowed is not None and item not in allowed]
        if bad or not items:
            raise argparse.ArgumentTypeError(f"expected a comma-separated subset of {allowed}, got {text!r}")
        return items
    return parse


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=csv_list(SCENES), default=SCENES, help="e.g. wall,sphere")
    parser.add_argument("--techniques", type=csv_list(TECHNIQUES), default=TECHNIQUES,
                        help="subset of T,N,P,S,R,D")
    parser.add_argument("--threads", type=csv_list(None, int), default=[2, 1], help="e.g. 2,1")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds per workload")
    parser.add_argument("--dice-rates", type=csv_list(None, float), default=[1.0, 0.7],
                        help="knurl's adaptive dicing rates (pixels) timed against sphere D")
    parser.add_argument("--frames", type=int, default=30, help="timed frames per run")
    parser.add_argument("--warmup", type=int, default=5, help="warm-up frames per run")
    parser.add_argument("--build-dir", type=Path, default=ROOT / "build")
    parser.add_argument("--out-dir", type=Path, default=None,
                        help="frame images (default: BUILD_DIR/compare)")
    parser.add_argument("--results", default=str(ROOT / "bench" / "RESULTS.md"),
                        help="markdown output; empty string to skip writing")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="build parallelism")
    parser.add_argument("--no-build", action="store_true", help="use the binaries as they are")
    args = parser.parse_args()
    if args.rounds < 1 or args.frames < 1 or args.warmup < 0 or any(t < 1 for t in args.threads):
        parser.error("--rounds, --frames and --threads must be >= 1, --warmup >= 0")
    if any(not 0.25 <= rate <= 64 for rate in args.dice_rates):
        parser.error("--dice-rates must lie in [0.25, 64] (knurl's --dice-rate range)")
    args.out_dir = args.out_dir or args.build_dir / "compare"
    return args


def build(args):
    if not (args.build_dir / "CMakeCache.txt").exists():
        log(f"configuring {args.build_dir}")
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(args.build_dir),
                        "-DCMAKE_BUILD_TYPE=Release"], check=True)
    # One target at a time, so a knurl that does not build yet still leaves the llvmpipe column.
    for target in ["knurl", "knurl_peer"]:
        log(f"building {target}")
        result = subprocess.run(["cmake", "--build", str(args.build_dir), "--target", target,
                                 "-j", str(args.jobs)])
        if result.returncode != 0:
            log(f"warning: building {target} failed; its column will read n/a")


def last_json_line(text):
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return None


def run_json(command, env=None, required_key="median_ms"):
    """Runs `command`; returns (parsed last JSON line, None) or (None, error text)."""
    shown = " ".join(shlex.quote(str(c)) for c in command)
    try:
        result = subprocess.run([str(c) for c in command], capture_output=True, text=True,
                                env=env, timeout=RUN_TIMEOUT_S, stdin=subprocess.DEVNULL)
    except FileNotFoundError:
        return None, f"{command[0]} not found"
    except subprocess.TimeoutExpired:
        return None, f"timed out after {RUN_TIMEOUT_S} s: {shown}"
    parsed = last_json_line(result.stdout)
    if result.returncode != 0 or parsed is None or required_key not in parsed:
        detail = (result.stderr.strip().splitlines() or result.stdout.strip().splitlines() or ["no output"])[-1]
        return None, f"exit {result.returncode}: {detail} ({shown})"
    return parsed, None


class Renderer:
    """One side of the comparison: how to run a workload and where its frame goes."""

    def __init__(self, name, binary, make_command, make_env):
        self.name = name
        self.binary = binary
        self.make_command = make_command
        self.make_env = make_env


def knurl_renderer(args, name="knurl", extra=()):
    binary = args.build_dir / "knurl"

    def command(scene, technique, threads, png):
        return [binary, "bench", "--scene", f"bench-{scene}", "--technique", KNURL_TECHNIQUE[technique],
                "--threads", threads, "--frames", args.frames, "--warmup", args.warmup, "--json", "-o", png,
                *extra]
    return Renderer(name, binary, command, lambda threads: None)


def llvmpipe_renderer(args):
    binary = args.build_dir / "bench" / "peer" / "knurl_peer"

    def command(scene, technique, threads, png):
        return [binary, "--scene", scene, "--technique", technique, "--frames", args.frames,
                "--warmup", args.warmup, "--json", "-o", png]
    return Renderer("llvmpipe", binary, command,
                    lambda threads: dict(os.environ, LP_NUM_THREADS=str(threads)))


def measure(args, renderers, scene, technique, threads):
    """Alternating rounds; returns {renderer name: {"medians": [...], "last": json, "png": Path, "error": str}}."""
    out = {}
    for r in renderers:
        png = args.out_dir / f"{scene}_{technique}_t{threads}_{r.name}.png"
        out[r.name] = {"medians": [], "last": None, "png": png, "error": None}
    for round_index in range(args.rounds):
        order = renderers if round_index % 2 == 0 else list(reversed(renderers))
        for r in order:
            slot = out[r.name]
            if slot["error"]:
                continue  # failed once on this workload: repeating would fail the same way
            parsed, error = run_json(r.make_command(scene, technique, threads, slot["png"]), r.make_env(threads))
            if error:
                slot["error"] = error
                log(f"  {r.name}: {error}")
                continue
            slot["medians"].append(float(parsed["median_ms"]))
            slot["last"] = parsed
            log(f"  round {round_index + 1}/{args.rounds} {r.name}: median {parsed['median_ms']:.2f} ms")
    return out


def psnr(knurl_binary, a, b):
    if not (a.exists() and b.exists()):
        return None
    parsed, error = run_json([knurl_binary, "diff", a, b, "--json"], required_key="psnr_db")
    if error:
        log(f"  psnr: {error}")
        return None
    value = parsed["psnr_db"]
    return float("inf") if value is None or value == "inf" else float(value)


def adaptive_dicing(args, knurl, llvmpipe, threads):
    """knurl's adaptive dicing of sphere D at each --dice-rates against llvmpipe's uniform D, and every
    sphere D frame's PSNR against the exact image; returns markdown lines (empty if not measured)."""
    reference = args.out_dir / "sphere_D_reference.png"
    log("sphere D: the exact reference image")
    result = subprocess.run([str(knurl.binary), "reference", "--scene", "bench-sphere", "--technique",
                             "displacement", "--threads", str(threads), "-o", str(reference)],
                            capture_output=True, text=True, timeout=RUN_TIMEOUT_S, stdin=subprocess.DEVNULL)
    if result.returncode != 0 or not reference.exists():
        log(f"  reference failed: {(result.stderr.strip().splitlines() or ['no output'])[-1]}")
        return []
    uniform = {name: args.out_dir / f"sphere_D_t{threads}_{name}.png" for name in ("knurl", "llvmpipe")}
    table = ["| knurl dicing | knurl ms | llvmpipe ms (uniform 16) | ratio (llvmpipe / knurl) | "
             "PSNR vs exact: knurl | PSNR vs exact: llvmpipe |", "|---|---|---|---|---|---|"]
    table.append(f"| uniform 16 (the table above) | | | | {fmt_psnr(psnr(knurl.binary, uniform['knurl'], reference))} | "
                 f"{fmt_psnr(psnr(knurl.binary, uniform['llvmpipe'], reference))} |")
    configs = [(rate, normals) for rate in args.dice_rates for normals in ("normal-map", "surface")]
    for rate, normals in configs:
        log(f"sphere D, knurl --dice-rate {rate:g} --displacement-normals {normals}, threads={threads}")
        adaptive = knurl_renderer(args, f"knurl-dice{rate:g}-{normals}",
                                  ["--dice-rate", f"{rate:g}", "--displacement-normals", normals])
        measured = measure(args, [adaptive, llvmpipe], "sphere", "D", threads)
        k, l = measured[adaptive.name], measured["llvmpipe"]
        ratio = fmt_ratio(l["medians"], k["medians"])
        table.append(f"| adaptive, --dice-rate {rate:g}, {normals} normals | {fmt_ms(k['medians'])} | "
                     f"{fmt_ms(l['medians'])} | {ratio} | "
                     f"{fmt_psnr(psnr(knurl.binary, k['png'], reference))} | "
                     f"{fmt_psnr(psnr(knurl.binary, l['png'], reference))} |")
    print("\n".join(table))
    return [
        "## Adaptive dicing (sphere D)",
        "",
        "knurl's adaptive dicing (`--dice-rate`, micro-edges of about that many pixels; shaded from the",
        "normal map or from the displaced surface's own normals, `--displacement-normals`) against llvmpipe's",
        f"uniform level 16, {threads} threads, timed alternately as above; every frame against the exact",
        "ray-marched image of the displaced surface (`knurl reference`, 9 samples per pixel), so",
        "\"better or equal image\" reads as a PSNR at least llvmpipe's. Target: ratio >= 20.",
        "",
        *table,
        "",
    ]


def fmt_ratio(llvmpipe_medians, knurl_medians):
    if not (llvmpipe_medians and knurl_medians):
        return "n/a"
    return f"{statistics.median(llvmpipe_medians) / statistics.median(knurl_medians):.2f}"


def fmt_ms(values):
    return f"{statistics.median(values):.1f}" if values else "n/a"


def fmt_psnr(value):
    if value is None:
        return "n/a"
    return "inf" if value == float("inf") else f"{value:.1f}"


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def load_average():
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def git_revision():
    result = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
                            capture_output=True, text=True)
    return result.stdout.strip() or "unknown"


def main():
    args = parse_args()
    if not args.no_build:
        build(args)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    knurl, llvmpipe = knurl_renderer(args), llvmpipe_renderer(args)
    for r in (knurl, llvmpipe):
        if not r.binary.exists():
            log(f"warning: {r.binary} does not exist; the {r.name} column will read n/a")

    started = datetime.datetime.now(datetime.timezone.utc)
    load_before = load_average()
    rows, frame_checks, driver = [], {}, {}
    for scene in args.scenes:
        for technique in args.techniques:
            for threads in args.threads:
                log(f"{scene} {technique} threads={threads}")
                result = measure(args, [knurl, llvmpipe], scene, technique, threads)
                k, l = result["knurl"], result["llvmpipe"]
                if l["last"]:
                    driver = {key: l["last"].get(key) for key in ("renderer_string", "gl_version")}
                    frame_checks[(scene, technique)] = (l["last"].get("primitives"), l["last"].get("coverage"))
                value = psnr(knurl.binary, k["png"], l["png"]) if k["last"] and l["last"] else None
                ratio = fmt_ratio(l["medians"], k["medians"])
                rows.append({"scene": scene, "technique": technique, "threads": threads,
                             "knurl": fmt_ms(k["medians"]), "llvmpipe": fmt_ms(l["medians"]),
                             "ratio": ratio, "psnr": value,
                             "errors": [f"{name}: {slot['error']}" for name, slot in result.items() if slot["error"]]})

    adaptive_threads = 2 if 2 in args.threads else args.threads[0]
    adaptive = (adaptive_dicing(args, knurl, llvmpipe, adaptive_threads)
                if "sphere" in args.scenes and "D" in args.techniques and args.dice_rates else [])

    table = ["| scene | technique | threads | knurl ms | llvmpipe ms | ratio (llvmpipe / knurl) | PSNR dB |",
             "|---|---|---|---|---|---|---|"]
    for row in rows:
        table.append(f"| {row['scene']} | {row['technique']} | {row['threads']} | {row['knurl']} | "
                     f"{row['llvmpipe']} | {row['ratio']} | {fmt_psnr(row['psnr'])} |")
    print("\n".join(table))

    below = [f"{r['scene']} {r['technique']} (threads {r['threads']}): {fmt_psnr(r['psnr'])} dB"
             for r in rows if r["psnr"] is not None and r["psnr"] < PSNR_THRESHOLD_DB]
    missing = [f"{r['scene']} {r['technique']} (threads {r['threads']})" for r in rows if r["psnr"] is None]
    checks = ["| scene | technique | primitives (spec) | coverage (spec) |", "|---|---|---|---|"]
    for (scene, technique), (primitives, coverage) in frame_checks.items():
        spec_primitives, spec_coverage = SPEC_FRAME[(scene, technique == "D")]
        coverage_text = f"{coverage:.4f}" if isinstance(coverage, (int, float)) else "n/a"
        checks.append(f"| {scene} | {technique} | {primitives} ({spec_primitives}) | "
                      f"{coverage_text} ({spec_coverage:.4f}) |")

    if not args.results:
        return 0
    lines = [
        "# knurl vs Mesa llvmpipe",
        "",
        "Written by `bench/compare_llvmpipe.sh`; the workloads are those of `shared/bench-spec.md`",
        "(1920x1080, the same textures, meshes, cameras and shading in both renderers).",
        "",
        f"- CPU: {cpu_model()}, {os.cpu_count()} logical cores",
        f"- date: {started.strftime('%Y-%m-%d %H:%M UTC')}; knurl revision {git_revision()}",
        f"- llvmpipe: `{driver.get('renderer_string') or 'n/a'}`, GL `{driver.get('gl_version') or 'n/a'}`",
        f"- method: per workload {args.rounds} rounds, knurl and llvmpipe alternating (order flipped every",
        f"  round); each run is the median of {args.frames} frames after {args.warmup} warm-up frames",
        "  (clear + draw + finish); the table shows the median of the run medians. Threads: knurl",
        "  `--threads N`, llvmpipe `LP_NUM_THREADS=N`.",
        f"- load average before / after: {load_before} / {load_average()} (the machine is shared; only",
        "  the ratio of alternated runs is meaningful)",
        f"- image agreement: PSNR of knurl's frame against llvmpipe's (`knurl diff`); threshold",
        f"  **>= {PSNR_THRESHOLD_DB:.0f} dB**.",
        "",
        *table,
        "",
    ]
    if below:
        lines += ["Below the PSNR threshold: " + "; ".join(below) + ".", ""]
    if missing:
        lines += ["No PSNR for: " + "; ".join(missing) + ".", ""]
    errors = [f"- {r['scene']} {r['technique']} (threads {r['threads']}) {e}" for r in rows for e in r["errors"]]
    if errors:
        lines += ["Failed runs:", "", *errors, ""]
    lines += adaptive
    lines += [
        "## llvmpipe frame checks",
        "",
        "GL_PRIMITIVES_GENERATED of the first frame and coverage (fraction of pixels differing from the",
        "clear colour) of the last, against bench-spec.md 4.2, 4.3 and section 5:",
        "",
        *checks,
        "",
        "## Notes",
        "",
        "- llvmpipe (Mesa 22.3) renders wrong triangles, with no GL error, when one draw's tessellated",
        "  output exceeds 65,535 vertices (bench-spec.md section 5 traces it to `uint16_t` indices of its",
        "  tessellation evaluation output). Submitted as a single draw, D on the sphere (16128 patches x",
        "  217 vertices) comes out with holes (coverage 0.1166 instead of 0.1252). The peer therefore",
        "  submits it as one draw per latitude band (at most 256 patches = 55,552 vertices); the",
        "  patches, their order and the triangles are the same as in a single draw.",
        "- bench-spec.md notes that llvmpipe runs its vertex and tessellation stages on the application",
        "  thread, so D on the sphere gains little from a second thread.",
        "",
    ]
    Path(args.results).write_text("\n".join(lines))
    log(f"wrote {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
