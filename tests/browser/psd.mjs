// psd.mjs — the page's Welch PSD (clients/dashboard/js/psd.js) against closed forms, in node
// (no browser needed: the file is plain script, evaluated in a fresh context):
//   - a sine A·sin(2π f0 t) at a bin centre peaks in that bin and integrates to A²/2 (Parseval;
//     the Hann window's power is normalised out);
//   - white noise of variance σ² has a flat one-sided density 2σ²/fs;
//   - the FFT equals a direct DFT of random data.
import fs from "node:fs";
import path from "node:path";
import vm from "node:vm";

const src = fs.readFileSync(path.join(process.env.SOURCE_DIR, "clients/dashboard/js/psd.js"), "utf8");
const ctx = vm.createContext({ Math, Float64Array, Number });
vm.runInContext(src + "\nthis.welchPsd = welchPsd; this.fftInPlace = fftInPlace; this.defaultSegment = defaultSegment;", ctx);
let fails = 0;
const check = (d, c, detail) => { console.log((c ? "ok   - " : "FAIL - ") + d + (c || detail === undefined ? "" : ` (${detail})`)); if (!c) fails++; };

// 1. sine at a bin centre
{
  const fs_ = 200, n = 4096, nseg = 512, A = 3, f0 = 25 * fs_ / nseg;   // bin 25
  const x = Array.from({ length: n }, (_, i) => A * Math.sin(2 * Math.PI * f0 * i / fs_));
  const w = ctx.welchPsd(x, fs_, nseg);
  let k = 0;
  w.p.forEach((v, j) => { if (v > w.p[k]) k = j; });
  const area = w.p.reduce((a, v) => a + v, 0) * fs_ / nseg;
  check(`sine at ${f0} Hz peaks at ${w.f[k]} Hz`, k === 25);
  check(`sine integrates to A²/2 = ${A * A / 2} (got ${area.toFixed(5)}, 0.1 %)`, Math.abs(area - A * A / 2) < 1e-3 * A * A / 2);
  check(`${w.segments} segments of 512 with 50 % overlap in 4096 samples`, w.segments === 15);
}
// 2. white noise: flat at 2σ²/fs (xorshift noise, uniform on [-1, 1): σ² = 1/3)
{
  let s = 88172645463325252n;
  const rnd = () => { s ^= s << 13n; s &= (1n << 64n) - 1n; s ^= s >> 7n; s ^= s << 17n; s &= (1n << 64n) - 1n; return Number(s >> 11n) / 2 ** 53; };
  const fs_ = 100, n = 1 << 17, nseg = 256;
  const x = Array.from({ length: n }, () => 2 * rnd() - 1);
  const w = ctx.welchPsd(x, fs_, nseg);
  const mid = w.p.slice(1, -1), mean = mid.reduce((a, v) => a + v, 0) / mid.length, want = 2 * (1 / 3) / fs_;
  check(`white noise density ${mean.toExponential(4)} = 2σ²/fs ${want.toExponential(4)} (2 %)`, Math.abs(mean - want) < 0.02 * want);
}
// 3. FFT against the direct DFT
{
  const n = 64, re = [], im = [];
  for (let i = 0; i < n; i++) { re.push(Math.sin(i * 1.7) + 0.3 * Math.cos(i * i)); im.push(Math.cos(i * 0.4)); }
  const r2 = Float64Array.from(re), i2 = Float64Array.from(im);
  ctx.fftInPlace(r2, i2);
  let err = 0;
  for (let k = 0; k < n; k++) {
    let sr = 0, si = 0;
    for (let t = 0; t < n; t++) { const a = -2 * Math.PI * k * t / n; sr += re[t] * Math.cos(a) - im[t] * Math.sin(a); si += re[t] * Math.sin(a) + im[t] * Math.cos(a); }
    err = Math.max(err, Math.abs(sr - r2[k]), Math.abs(si - i2[k]));
  }
  check(`FFT = direct DFT (max error ${err.toExponential(2)})`, err < 1e-10);
}
check("too short or non-finite input gives no spectrum", ctx.welchPsd([1, 2, 3], 10, 16) === null && ctx.welchPsd(Array(32).fill(NaN), 10, 16) === null);
check("default segment: the largest power of two ≤ n/4, capped", ctx.defaultSegment(1601, 1024) === 256 && ctx.defaultSegment(100000, 1024) === 1024);
if (fails) { console.log(`${fails} check(s) failed`); process.exit(1); }
console.log("all checks passed");
