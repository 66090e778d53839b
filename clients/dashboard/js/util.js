// util.js — small helpers shared by the page's scripts: DOM building, number formatting,
// CSV text and file downloads (a blob URL clicked through a temporary <a download>, so the
// page needs no server route to export).
"use strict";
const $ = (id) => document.getElementById(id);
const query = new URLSearchParams(location.search);
const COLORS = ["#1f6feb", "#d1242f", "#1a7f37", "#9a6700", "#8250df", "#bf3989", "#0a7e8c", "#57606a"];

function el(tag, attrs, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "text") e.textContent = v;
    else if (k === "on") for (const [ev, fn] of Object.entries(v)) e.addEventListener(ev, fn);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? "" : v);
  }
  for (const k of kids) if (k !== null && k !== undefined) e.append(k);
  return e;
}
function setState(node, state, text) { node.dataset.state = state; node.textContent = text || state; }
function fmt(v) {
  return v === null || v === undefined || (typeof v === "number" && !Number.isFinite(v)) ? "—"
    : typeof v === "number" ? String(+v.toPrecision(6)) : String(v);
}
// A unit as shown after a value ("" for the dimensionless "1").
function unitOf(u) { return u && u !== "1" ? u : ""; }
function withUnit(v, u) { const s = fmt(v); return s === "—" || !unitOf(u) ? s : s + " " + u; }

// CSV: a header row and rows of values; numbers at full precision (shortest round trip),
// missing values empty, text quoted when it holds a comma, quote or newline.
function csvText(header, rows) {
  const cell = (v) => {
    if (v === null || v === undefined || (typeof v === "number" && !Number.isFinite(v))) return "";
    const s = String(v);
    return /[",\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
  };
  return [header, ...rows].map((r) => r.map(cell).join(",")).join("\n") + "\n";
}
function download(name, blob) {
  const a = el("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}
function downloadCsv(name, header, rows) { download(name, new Blob([csvText(header, rows)], { type: "text/csv" })); }

// PNG of a chart: its canvas on white with the title and the legend lines written above.
function downloadPng(name, canvas, title, lines) {
  const dpr = window.devicePixelRatio || 1, lh = 18 * dpr, head = lh * (1 + lines.length) + 8 * dpr;
  const out = el("canvas");
  out.width = canvas.width;
  out.height = canvas.height + head;
  const g = out.getContext("2d");
  g.fillStyle = "#fff";
  g.fillRect(0, 0, out.width, out.height);
  g.font = `${14 * dpr}px system-ui, sans-serif`;
  g.fillStyle = "#1d2430";
  g.fillText(title, 8 * dpr, lh);
  lines.forEach((l, i) => { g.fillStyle = l.color || "#1d2430"; g.fillText(l.text, 8 * dpr, lh * (i + 2)); });
  g.drawImage(canvas, 0, head);
  out.toBlob((b) => download(name, b), "image/png");
}
