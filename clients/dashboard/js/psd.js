// psd.js — Welch's power spectral density of a uniformly sampled channel, computed in the
// page: Hann-windowed segments of nseg samples (a power of two) with 50 % overlap, each
// mean-removed, averaged periodograms scaled as a one-sided density (unit²/Hz), so the area
// under the curve is the signal's variance. The same estimator the nibble model applies on
// its own clock (lib/core spectra, FFTW); here on the frames the daemon streamed.
"use strict";

// In-place iterative radix-2 FFT of re/im (length a power of two).
function fftInPlace(re, im) {
  const n = re.length;
  for (let i = 1, j = 0; i < n; i++) {           // bit-reversal permutation
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) { [re[i], re[j]] = [re[j], re[i]]; [im[i], im[j]] = [im[j], im[i]]; }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const ang = -2 * Math.PI / len, wr = Math.cos(ang), wi = Math.sin(ang);
    for (let i = 0; i < n; i += len) {
      let cr = 1, ci = 0;
      for (let k = 0; k < len / 2; k++) {
        const a = i + k, b = a + len / 2;
        const tr = re[b] * cr - im[b] * ci, ti = re[b] * ci + im[b] * cr;
        re[b] = re[a] - tr; im[b] = im[a] - ti;
        re[a] += tr; im[a] += ti;
        const nr = cr * wr - ci * wi;
        ci = cr * wi + ci * wr; cr = nr;
      }
    }
  }
}

// welchPsd(x, fs, nseg): {f: [Hz], p: [unit²/Hz], segments} or null when x is shorter than
// one segment or holds a non-finite value.
function welchPsd(x, fs, nseg) {
  if (x.length < nseg || x.some((v) => !Number.isFinite(v))) return null;
  const w = new Float64Array(nseg);
  let wss = 0;
  for (let i = 0; i < nseg; i++) { w[i] = 0.5 - 0.5 * Math.cos(2 * Math.PI * i / nseg); wss += w[i] * w[i]; }
  const half = nseg / 2, acc = new Float64Array(half + 1), step = nseg / 2;
  let segments = 0;
  for (let s = 0; s + nseg <= x.length; s += step) {
    let mean = 0;
    for (let i = 0; i < nseg; i++) mean += x[s + i];
    mean /= nseg;
    const re = new Float64Array(nseg), im = new Float64Array(nseg);
    for (let i = 0; i < nseg; i++) re[i] = (x[s + i] - mean) * w[i];
    fftInPlace(re, im);
    for (let k = 0; k <= half; k++) acc[k] += re[k] * re[k] + im[k] * im[k];
    segments++;
  }
  const f = [], p = [];
  for (let k = 0; k <= half; k++) {
    const one = k === 0 || k === half ? 1 : 2;  // one-sided: fold the negative frequencies
    f.push(k * fs / nseg);
    p.push(one * acc[k] / (segments * fs * wss));
  }
  return { f, p, segments };
}

// The largest power of two not above n / 4 (at least 4 segments' worth), capped at cap.
function defaultSegment(n, cap) {
  let s = 16;
  while (s * 2 <= n / 4 && s * 2 <= cap) s *= 2;
  return s;
}
