// lib.mjs — shared by the playwright tests of the dashboard (tests/browser/*.mjs, each started
// by its .sh twin against a steerlabd the script started on 127.0.0.1). Debian's Chromium,
// driven by playwright-core from clients/dashboard/node_modules (npm ci; never a downloaded
// browser), headless, a fresh profile, every request to anything but the daemon aborted and
// counted. Checks print like tests/api/common.bash; screenshots go to $ARTEFACTS.
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import zlib from "node:zlib";

const SOURCE_DIR = process.env.SOURCE_DIR;
const require = createRequire(path.join(SOURCE_DIR, "clients/dashboard/package.json"));
const { chromium } = require("playwright-core");

export const URL_ = process.env.URL;
export const ARTEFACTS = process.env.ARTEFACTS;
let fails = 0, foreign = [];
export function ok(d) { console.log("ok   - " + d); }
export function bad(d) { console.log("FAIL - " + d); fails++; }
export function check(d, cond, detail) { if (cond) ok(d); else bad(d + (detail !== undefined ? ` (${detail})` : "")); return cond; }
export function near(a, b, tol) { return Number.isFinite(a) && Number.isFinite(b) && Math.abs(a - b) <= tol; }

// Bounded in wall time whatever happens (ctest's TIMEOUT is the last resort).
export function deadline(seconds) {
  const t = setTimeout(() => { console.log(`FAIL - the test ran past ${seconds} s`); process.exit(1); }, seconds * 1000);
  t.unref();
}

export async function launch() {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "sl-chromium-"));
  process.on("exit", () => fs.rmSync(profile, { recursive: true, force: true }));   // also on failure
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1920, height: 1080 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--disable-default-apps", "--disable-extensions", "--no-default-browser-check",
      "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1"],
    timeout: 60000,
  });
  ctx.setDefaultTimeout(60000);
  const origin = new URL(URL_).origin;
  await ctx.route("**/*", (route) => {
    const u = route.request().url();
    if (u.startsWith(origin + "/") || u.startsWith("blob:") || u.startsWith("data:")) return route.continue();
    foreign.push(u);
    return route.abort();
  });
  const page = ctx.pages()[0] || (await ctx.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  return { ctx, page, errors, profile };
}

export async function finish(b) {
  check("the page asked nothing of other hosts", foreign.length === 0, foreign.join(" "));
  check("no script error on the page", b.errors.length === 0, b.errors.join(" | "));
  await b.ctx.close();
  fs.rmSync(b.profile, { recursive: true, force: true });
  if (fails) { console.log(`${fails} check(s) failed`); process.exit(1); }
  console.log("all checks passed");
  process.exit(0);
}

export async function shot(page, name, locator) {
  const file = path.join(ARTEFACTS, name + ".png");
  if (locator) await locator.screenshot({ path: file });
  else await page.screenshot({ path: file, fullPage: false });
  console.log("     screenshot " + file);
}

// The text of one downloaded file, after clicking the button that makes it.
export async function downloadOf(page, locator) {
  const [dl] = await Promise.all([page.waitForEvent("download"), locator.click()]);
  const file = path.join(ARTEFACTS, dl.suggestedFilename());
  await dl.saveAs(file);
  return { name: dl.suggestedFilename(), file, bytes: fs.readFileSync(file) };
}

// CSV as the page writes it: a header and rows; numbers as numbers, empty cells null.
export function parseCsv(text) {
  const rows = [];
  for (const line of text.trim().split("\n")) {
    const cells = [];
    let cur = "", q = false;
    for (let i = 0; i < line.length; i++) {
      const ch = line[i];
      if (q) { if (ch === '"' && line[i + 1] === '"') { cur += '"'; i++; } else if (ch === '"') q = false; else cur += ch; }
      else if (ch === '"') q = true;
      else if (ch === ",") { cells.push(cur); cur = ""; }
      else cur += ch;
    }
    cells.push(cur);
    rows.push(cells);
  }
  const [header, ...body] = rows;
  return { header, rows: body.map((r) => r.map((c) => (c === "" ? null : Number.isFinite(Number(c)) ? Number(c) : c))) };
}

// A PNG's width, height and the share of its pixels' bytes that are not white (decoded with
// zlib: 8-bit RGBA, the only kind canvas.toBlob writes).
export function pngInfo(buf) {
  if (buf.subarray(0, 8).toString("hex") !== "89504e470d0a1a0a") return null;
  let off = 8, w = 0, h = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), type = buf.toString("ascii", off + 4, off + 8);
    if (type === "IHDR") { w = buf.readUInt32BE(off + 8); h = buf.readUInt32BE(off + 12); }
    if (type === "IDAT") idat.push(buf.subarray(off + 8, off + 8 + len));
    off += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  let ink = 0;
  for (let i = 0; i < raw.length; i++) if (raw[i] < 200) ink++;
  return { w, h, ink: ink / raw.length };
}

export async function api(p, body) {
  const res = await fetch(URL_ + p, body === undefined ? {} : { method: "POST", body: JSON.stringify(body), headers: { "Content-Type": "application/json" } });
  return res.json();
}
export async function waitSweep(id) {
  for (let i = 0; i < 600; i++) {
    const d = await api("/v1/sweeps/" + id);
    if (d.sweep.state === "done" || d.sweep.state === "canceled") return d;
    await new Promise((r) => setTimeout(r, 100));
  }
  return null;
}

// Page helpers: open a link, run the form, wait for a state.
export async function open(page, query) { await page.goto(URL_ + "/" + query); await page.waitForSelector("#models li"); }
export async function runForm(page) {
  await page.click("#run");
  await page.waitForFunction(() => ["done", "error", "canceled", "invalid"].includes(document.getElementById("state").dataset.state), null, { timeout: 120000 });
  return page.textContent("#state");
}
export async function setField(page, id, value) { await page.fill("#" + id, String(value)); }
// Metric values of the run shown in the metrics table, by name.
export async function shownMetrics(page) {
  return page.$$eval("#metrics tbody tr", (rows) => Object.fromEntries(rows.map((r) => [r.id.slice(2), r.children[1].textContent])));
}
// The page's own formatting of a metric value (six significant digits, — for null).
export function fmt(v) { return v === null || v === undefined ? "—" : typeof v === "number" ? String(+v.toPrecision(6)) : String(v); }
// Shoelace area of a closed loop given as point lists.
export function loopArea(xs, ys) {
  let a = 0;
  for (let i = 0; i < xs.length; i++) { const j = (i + 1) % xs.length; a += xs[i] * ys[j] - xs[j] * ys[i]; }
  return Math.abs(a) / 2;
}
