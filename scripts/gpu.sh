#!/usr/bin/env bash
# The GPU section: on a machine with an NVIDIA GPU and its OpenCL driver, builds fcv (Release,
# with OpenCL), measures the device's FMA peak with a small OpenCL kernel, runs the RBF OpenCL
# cases and the shear-warp cases of the paper suite on the NVIDIA platform
# (FCV_OPENCL_PLATFORM, accelerated/rbf/octree_opencl.h) and writes reports/gpu/: results.json
# (fcv run's result file), peak.json, machine.json (fcv machine: the CPU's peak), frames.txt (steady frames with one chunk and with the
# default chunking) and index.md (device, driver, frames/s, error, fraction of the FMA peak).
# Never needed to build fcv or to pass its tests. No network: it uses what scripts/install-deps.sh
# installed (it runs that script only when something is missing) and the driver. About 5–10
# minutes on a 16-core machine (the RBF cases' errors need the full double sum on the CPU).
#
#   bash scripts/gpu.sh [--platform TEXT] [--out DIR] [--build DIR] [--quick]
#
#   --platform TEXT  OpenCL platform to use (substring of its name or vendor; default nvidia).
#                    `--platform pocl` runs the same path on PoCL (a check of the script on a CPU).
#   --out DIR        where the section goes (default reports/gpu; replaced only when complete)
#   --build DIR      build folder (default build/gpu)
#   --quick          the first RBF case at 100², its OpenCL variants only, and no shear-warp
#                    cases (a check of the script)
#
# Exit status: 0 done; 3 no OpenCL driver for the platform (said on stderr; nothing written);
# 2 bad usage; anything else: a build or run failure.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

platform=nvidia
out=reports/gpu
build=build/gpu
quick=0
while [ $# -gt 0 ]; do
  case "$1" in
    --platform) platform=${2:?--platform needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --build) build=${2:?--build needs a folder}; shift 2 ;;
    --quick) quick=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "usage: bash scripts/gpu.sh [--platform TEXT] [--out DIR] [--build DIR] [--quick]" >&2; exit 2 ;;
  esac
done
say() { echo "gpu.sh: $*" >&2; }
lower() { tr '[:upper:]' '[:lower:]' <<<"$1"; }

# ---- 1. the OpenCL driver ---------------------------------------------------------------------
# The ICD loader reads /etc/OpenCL/vendors/*.icd. NVIDIA's driver installs nvidia.icd, but a
# container that mounts only the driver's libraries may lack it: then an ICD file naming
# libnvidia-opencl.so.1 in a private folder (OCL_ICD_VENDORS) does the same.
if [ "$(lower "$platform")" = nvidia ]; then
  if [ -e /etc/OpenCL/vendors/nvidia.icd ]; then
    say "NVIDIA OpenCL ICD: /etc/OpenCL/vendors/nvidia.icd ($(cat /etc/OpenCL/vendors/nvidia.icd))"
  else
    lib=$(ldconfig -p 2>/dev/null | awk '/libnvidia-opencl\.so\.1/ {print $NF; exit}')
    if [ -z "$lib" ]; then
      for d in /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/local/nvidia/lib64 /usr/lib/wsl/lib; do
        [ -e "$d/libnvidia-opencl.so.1" ] && lib=$d/libnvidia-opencl.so.1 && break
      done
    fi
    if [ -z "$lib" ]; then
      say "no NVIDIA OpenCL driver here: neither /etc/OpenCL/vendors/nvidia.icd nor libnvidia-opencl.so.1"
      command -v nvidia-smi >/dev/null 2>&1 && say "(nvidia-smi is there: $(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null | head -1); the driver's OpenCL part is missing)"
      say "a CUDA port of the Gaussian batch kernel is not part of fcv; nothing was written"
      exit 3
    fi
    icd_dir=$(mktemp -d)
    trap 'rm -rf "$icd_dir"' EXIT
    echo "$lib" >"$icd_dir/nvidia.icd"
    export OCL_ICD_VENDORS=$icd_dir
    say "no /etc/OpenCL/vendors/nvidia.icd; using $lib through OCL_ICD_VENDORS=$icd_dir"
  fi
fi
if command -v clinfo >/dev/null 2>&1; then
  clinfo -l 2>/dev/null | sed 's/^/gpu.sh: clinfo: /' >&2 || true
fi

# ---- 2. build ---------------------------------------------------------------------------------
missing=()
for c in cmake ninja g++ python3; do command -v "$c" >/dev/null 2>&1 || missing+=("$c"); done
[ -e /usr/include/CL/cl.h ] || missing+=(opencl-headers)
[ -e /usr/include/CL/opencl.hpp ] || missing+=(opencl-clhpp-headers)
ldconfig -p 2>/dev/null | grep -q 'libOpenCL\.so (' || [ -e /usr/lib/x86_64-linux-gnu/libOpenCL.so ] || missing+=(ocl-icd-opencl-dev)
if [ ${#missing[@]} -gt 0 ]; then
  say "missing: ${missing[*]}; running scripts/install-deps.sh (needs the package mirror)"
  bash scripts/install-deps.sh
fi
say "building fcv (Release, OpenCL) in $build"
if [ -f "$build/CMakeCache.txt" ]; then  # an existing build folder keeps its generator and options
  cmake -S . -B "$build" -DFCV_WITH_OPENCL=ON >/dev/null
else
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DFCV_WITH_OPENCL=ON \
    -DFCV_BUILD_TESTS=OFF -DFCV_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target fcv
fcv=$root/$build/fcv

# ---- 3. the device's FMA peak (a small OpenCL program, built here) ------------------------------
work=$(mktemp -d "${TMPDIR:-/tmp}/fcv-gpu.XXXXXX")
cleanup() { rm -rf "$work"; [ -n "${icd_dir:-}" ] && rm -rf "$icd_dir"; return 0; }
trap cleanup EXIT
cat >"$work/peak.cpp" <<'PEAK'
// FMA peak of one OpenCL device: 12 independent chains of fma(x, a, b) in every work-item, float
// (one lane per work-item: a GPU's SIMT lanes), float8 and float16 (explicit vectors: a CPU
// device's SIMD; on AVX2 float8 fills the 16 registers without spilling), the best form kept,
// global size many times the compute units, the best of several runs of >= 0.2 s. 2 flops an FMA.
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

static std::string lower(std::string s) { for (char& c : s) c = char(std::tolower((unsigned char)c)); return s; }
static std::string platform_info(cl_platform_id p, cl_platform_info what) {
  char buf[1024] = {0}; clGetPlatformInfo(p, what, sizeof buf - 1, buf, nullptr); return buf;
}
static std::string device_info(cl_device_id d, cl_device_info what) {
  char buf[1024] = {0}; clGetDeviceInfo(d, what, sizeof buf - 1, buf, nullptr); return buf;
}
static std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) { if (c == '"' || c == '\\') o += '\\'; if ((unsigned char)c >= 0x20) o += c; }
  return o + "\"";
}

static const char* kSource = R"CLC(
kernel void peak(global float* out, float a, float b, int rounds) {
  const size_t i = get_global_id(0);
  VEC x0 = (VEC)(i * 1e-9f), x1 = x0 + 0.1f, x2 = x0 + 0.2f, x3 = x0 + 0.3f, x4 = x0 + 0.4f, x5 = x0 + 0.5f,
      x6 = x0 + 0.6f, x7 = x0 + 0.7f, x8 = x0 + 0.8f, x9 = x0 + 0.9f, x10 = x0 + 1.0f, x11 = x0 + 1.1f;
  for (int r = 0; r < rounds; ++r) {
    x0 = fma(x0, a, b); x1 = fma(x1, a, b); x2 = fma(x2, a, b); x3 = fma(x3, a, b);
    x4 = fma(x4, a, b); x5 = fma(x5, a, b); x6 = fma(x6, a, b); x7 = fma(x7, a, b);
    x8 = fma(x8, a, b); x9 = fma(x9, a, b); x10 = fma(x10, a, b); x11 = fma(x11, a, b);
  }
  const VEC s = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11;
  out[i] = dot((float4)(SUM4(s)), (float4)(1.0f));
}
)CLC";
constexpr int kChains = 12;

int main(int argc, char** argv) {
  const std::string wanted = argc > 1 ? lower(argv[1]) : "";
  cl_uint np = 0;
  if (clGetPlatformIDs(0, nullptr, &np) != CL_SUCCESS || np == 0) { std::fprintf(stderr, "peak: no OpenCL platform\n"); return 3; }
  std::vector<cl_platform_id> ps(np);
  clGetPlatformIDs(np, ps.data(), nullptr);
  cl_platform_id platform = nullptr; cl_device_id device = nullptr;
  for (auto p : ps) {
    if (!wanted.empty() && lower(platform_info(p, CL_PLATFORM_NAME)).find(wanted) == std::string::npos &&
        lower(platform_info(p, CL_PLATFORM_VENDOR)).find(wanted) == std::string::npos) continue;
    cl_uint nd = 0;
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &nd) != CL_SUCCESS || nd == 0) continue;
    std::vector<cl_device_id> ds(nd);
    clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, nd, ds.data(), nullptr);
    for (auto d : ds) {  // a GPU first, as the fcv variants choose
      cl_device_type t; clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof t, &t, nullptr);
      if (!device || (t & CL_DEVICE_TYPE_GPU)) { platform = p; device = d; }
      if (t & CL_DEVICE_TYPE_GPU) break;
    }
    if (device) break;
  }
  if (!device) { std::fprintf(stderr, "peak: no OpenCL device on a platform matching \"%s\"\n", wanted.c_str()); return 3; }
  cl_uint units = 0, mhz = 0;
  clGetDeviceInfo(device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, nullptr);
  clGetDeviceInfo(device, CL_DEVICE_MAX_CLOCK_FREQUENCY, sizeof mhz, &mhz, nullptr);
  cl_int err = 0;
  cl_context ctx = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
  cl_command_queue q = clCreateCommandQueue(ctx, device, 0, &err);
  double best = 0; std::string best_form;
  for (const char* form : {"float", "float8", "float16"}) {
    const std::string vec = form;
    const int width = vec == "float" ? 1 : vec == "float8" ? 8 : 16;
    const std::string opts = "-DVEC=" + vec + (width == 1 ? " -DSUM4(s)=s,0.0f,0.0f,0.0f" : width == 8 ? " -DSUM4(s)=s.s0123+s.s4567" :
                             " -DSUM4(s)=s.s0123+s.s4567+s.s89ab+s.scdef");
    cl_program prog = clCreateProgramWithSource(ctx, 1, &kSource, nullptr, &err);
    if (clBuildProgram(prog, 1, &device, opts.c_str(), nullptr, nullptr) != CL_SUCCESS) {
      char log[4096] = {0}; clGetProgramBuildInfo(prog, device, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, nullptr);
      std::fprintf(stderr, "peak: %s kernel did not build:\n%s\n", form, log); return 1;
    }
    cl_kernel k = clCreateKernel(prog, "peak", &err);
    const size_t global = size_t(std::max(units, 1u)) * (width == 1 ? 4096 : 64);
    cl_mem buf = clCreateBuffer(ctx, CL_MEM_WRITE_ONLY, global * sizeof(float), nullptr, &err);
    const float a = 0.999999f, b = 1e-7f;
    clSetKernelArg(k, 0, sizeof buf, &buf); clSetKernelArg(k, 1, sizeof a, &a); clSetKernelArg(k, 2, sizeof b, &b);
    // Doubles the rounds until a run takes 0.2 s, then keeps the best of 3 such runs.
    int rounds = 256, timed = 0;
    while (timed < 3) {
      clSetKernelArg(k, 3, sizeof rounds, &rounds);
      const auto t0 = std::chrono::steady_clock::now();
      if (clEnqueueNDRangeKernel(q, k, 1, nullptr, &global, nullptr, 0, nullptr, nullptr) != CL_SUCCESS) return 1;
      clFinish(q);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s < 0.2 && rounds < (1 << 28)) { rounds *= 2; continue; }
      ++timed;
      const double gflops = double(global) * rounds * kChains * width * 2 / s * 1e-9;
      if (gflops > best) { best = gflops; best_form = vec; }
    }
    clReleaseMemObject(buf); clReleaseKernel(k); clReleaseProgram(prog);
  }
  char driver[256] = {0};
  clGetDeviceInfo(device, CL_DRIVER_VERSION, sizeof driver - 1, driver, nullptr);
  std::printf("{\"platform\": %s, \"device\": %s, \"driver\": %s, \"device_version\": %s, \"compute_units\": %u, "
              "\"max_clock_mhz\": %u, \"fma_peak_gflop_per_s\": %.1f, \"peak_form\": %s}\n",
              json_string(platform_info(platform, CL_PLATFORM_NAME)).c_str(), json_string(device_info(device, CL_DEVICE_NAME)).c_str(),
              json_string(driver).c_str(), json_string(device_info(device, CL_DEVICE_VERSION)).c_str(), units, mhz, best,
              json_string(best_form).c_str());
  return 0;
}
PEAK
g++ -O2 -std=c++17 -o "$work/peak" "$work/peak.cpp" -lOpenCL
if ! "$work/peak" "$platform" >"$work/peak.json"; then
  rc=$?
  if [ "$rc" = 3 ]; then say "no OpenCL device on a platform matching '$platform'; nothing was written"; exit 3; fi
  say "the FMA peak kernel failed (exit $rc)"; exit "$rc"
fi
say "device: $(cat "$work/peak.json")"
"$fcv" machine --json --seconds 0.5 >"$work/machine.json" 2>/dev/null || echo '{}' >"$work/machine.json"  # the CPU's own FMA peak, for the CPU cases

# ---- 4. the cases -----------------------------------------------------------------------------
export FCV_OPENCL_PLATFORM=$platform
export OMP_WAIT_POLICY=passive   # TOOLCHAIN.md: OpenMP and PoCL in one process
python3 - "$root" "$work/gpu.json" "$quick" <<'SUITE'
import json, sys
root, dest, quick = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
def cases_of(suite, keep):
    j = json.load(open(f"{root}/bench/suites/{suite}.json"))
    return [c["name"] for c in j["cases"] if "name" in c and keep(c)]
rbf = cases_of("rbf", lambda c: "sweep" not in c and any(v.startswith("octree-opencl") for v in c.get("variants", [])))
shear = cases_of("paper", lambda c: any(v.startswith("shearwarp") for v in c.get("variants", [])))
cases = [{"include": f"{root}/bench/suites/rbf.json", "cases": rbf}]
if quick:  # a check of the script: the first RBF case at 100 x 100, the OpenCL variants only
    first = next(c for c in json.load(open(f"{root}/bench/suites/rbf.json"))["cases"] if c.get("name") == rbf[0])
    scene = first["scene"] if isinstance(first["scene"], dict) else f"{root}/bench/suites/{first['scene']}"
    rbf, shear = [rbf[0] + "-100"], []
    cases = [{"name": rbf[0], "scene": scene, "override": {"image": [100, 100]},
              "variants": ["octree-opencl", "octree-opencl-half"], "budget": first.get("budget", {})}]
if shear:
    cases.append({"include": f"{root}/bench/suites/paper.json", "cases": shear})
json.dump({"name": "gpu", "description": "scripts/gpu.sh: the RBF OpenCL cases and the paper suite's shear-warp cases",
           "repeat": 5, "max_seconds_per_case": 15, "cases": cases}, open(dest, "w"), indent=1)
print("gpu.sh: cases: " + ", ".join(rbf + shear), file=sys.stderr)
SUITE
status=0
"$fcv" run "$work/gpu.json" --out "$work/results.json" --case-timeout 240 || status=$?
[ "$status" -le 1 ] || { say "fcv run failed (exit $status)"; exit "$status"; }

# Steady frames of the RBF slices case, one chunk per frame against the default chunking (no
# error computed: fcv render without --metrics), to show what overlapping host and device gives.
scene=scenes/rbf/neghip_slices.json
{
  for chunking in default one; do
    for variant in octree-opencl octree-opencl-half; do
      if [ $chunking = one ]; then line=$(FCV_OPENCL_CHUNK_TILES=1000000 "$fcv" render $scene --variant $variant --repeat 30 2>&1 | tail -1)
      else line=$("$fcv" render $scene --variant $variant --repeat 30 2>&1 | tail -1); fi
      echo "$chunking $variant $line"
    done
  done
} >"$work/frames.txt"
cat "$work/frames.txt" >&2

# ---- 5. the section -----------------------------------------------------------------------------
python3 - "$work" "$platform" <<'INDEX'
import json, sys, statistics, datetime
work, platform = sys.argv[1], sys.argv[2]
def num(x, fmt):
    return "" if x is None else format(x, fmt)
peak = json.load(open(f"{work}/peak.json"))
cpu = json.load(open(f"{work}/machine.json"))
cpu_peak = (cpu.get("fma_peak") or {}).get("gflop_per_s_all_cores")
res = json.load(open(f"{work}/results.json"))
records = res.get("records", res if isinstance(res, list) else [])
P = peak["fma_peak_gflop_per_s"]
lines = ["# GPU section (scripts/gpu.sh)", "",
         f"Written {datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC by `scripts/gpu.sh --platform {platform}`.", "",
         f"- device: **{peak['device']}** on platform {peak['platform']} ({peak['device_version']}), driver {peak['driver']}, "
         f"{peak['compute_units']} compute units, {peak['max_clock_mhz']} MHz",
         f"- measured FMA peak: **{P:.0f} GFLOP/s** (independent FMA chains, {peak['peak_form']} per work-item, 2 flops an FMA)",
         f"- this machine's CPU: {(cpu.get('machine') or {}).get('cpu', '?')}, FMA peak {num(cpu_peak, '.0f')} GFLOP/s on all cores "
         f"({(cpu.get('fma_peak') or {}).get('isa', '?')} intrinsics, `fcv machine`)", "",
         "## RBF reconstruction (octree on OpenCL)", "",
         "Fractions of the FMA peak count only the Gaussians' FMAs (8 per lane slot, `gaussian_fmas`); "
         "over the whole frame they use the frame's median time, over the kernel alone `kernel_ms`.", "",
         "| case | variant | threads | code path | frame ms (median) | frames/s | max abs error | budget | kernel ms | FMA % of peak, frame | FMA % of peak, kernel |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
def med(r):
    t = r.get("time_ms") or {}
    return t.get("median")
other = []
for r in records:
    c = r.get("counters", {})
    if r.get("technique") != "rbf":
        other.append(r); continue
    m = med(r)
    fmas = c.get("gaussian_fmas")
    frame_pct = f"{100 * 2 * fmas / (m * 1e6) / P:.1f}" if fmas and m else ""
    kernel_pct = f"{100 * 2 * fmas / (c['kernel_ms'] * 1e6) / P:.1f}" if fmas and c.get("kernel_ms") else ""
    err = (r.get("error") or {}).get("max_abs")
    budget = "within" if r.get("within_budget") else ("OVER" if "within_budget" in r else "")
    fps = 1000 / m if m else None
    lines.append(f"| {r.get('case')} | {r.get('variant')} | {r.get('threads')} | {r.get('code_path', '')} | "
                 f"{num(m, '.2f')} | {num(fps, '.1f')} | {num(err, '.4g')} | {budget} | "
                 f"{num(c.get('kernel_ms'), '.2f')} | {frame_pct} | {kernel_pct} |")
lines += ["", "Steady frames of `neghip_slices` (30 frames, no error computed; `one` = FCV_OPENCL_CHUNK_TILES=1000000, "
          "the whole frame in one chunk, no host/device overlap):", "", "```"] + open(f"{work}/frames.txt").read().splitlines() + ["```", ""]
if other:
    lines += ["## Shear-warp cases of the paper suite (CPU variants and peers, on this machine's CPU)", "",
              "| case | variant | threads | frame ms (median) | PSNR dB | budget |", "|---|---|---|---|---|---|"]
    for r in other:
        m = med(r); e = r.get("error") or {}
        psnr = e.get("psnr_db")
        budget = "within" if r.get("within_budget") else ("OVER" if "within_budget" in r else "")
        lines.append(f"| {r.get('case')} | {r.get('variant')} | {r.get('threads')} | {num(m, '.2f')} | {num(psnr, '.1f')} | {budget} |")
open(f"{work}/index.md", "w").write("\n".join(lines) + "\n")
INDEX

# Swap the finished section in (the old one is removed only once the new one is complete).
mkdir -p "$(dirname "$out")"
stage=$(mktemp -d "$(dirname "$out")/.gpu.XXXXXX.tmp")
cp "$work/results.json" "$work/peak.json" "$work/machine.json" "$work/frames.txt" "$work/index.md" "$work/gpu.json" "$stage/"
[ -f "$out/README.md" ] && cp "$out/README.md" "$stage/"
chmod 755 "$stage"
if [ -e "$out" ]; then mv "$out" "$stage.old"; fi
mv "$stage" "$out"
rm -rf "$stage.old"
say "wrote $out/index.md"
