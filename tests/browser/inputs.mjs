// inputs.mjs — the Run tab's input tables (see inputs.sh). The channel rows and their ranges
// come from the daemon's model description, refusal texts of the daemon from the daemon itself
// (the same table posted directly), and the frames are checked against the table we wrote.
import { api, check, deadline, finish, fmt, launch, near, open, runForm, setField, shot, URL_ } from "./lib.mjs";

deadline(240);
const models = (await api("/v1/models")).models;
const eps = models.find((m) => m.name === "eps");
const without = models.find((m) => (m.inputs || []).length === 0);
const IN = "sw_angle_deg";
const row = eps.inputs.find((c) => c.name === IN);
const b = await launch(), page = b.page;
let posts = 0;
page.on("request", (r) => { if (r.method() === "POST" && new URL(r.url()).pathname === "/v1/runs") posts++; });
const rowSel = (name) => `[id="f-inputs.${name}"]`;
const hint = (name) => page.textContent(`${rowSel(name)} .hint`);
const isBad = (name) => page.$eval(rowSel(name), (f) => f.classList.contains("bad"));
const csvFile = (name, text) => ({ name, mimeType: "text/csv", buffer: Buffer.from(text) });

check("eps declares sw_angle_deg as an input", row !== undefined);
check("some model has no input channels", without !== undefined);
await open(page, "?model=eps");
check("eps: the inputs fieldset is shown", await page.isVisible("#inputs"));
const names = await page.$$eval("#input-rows .input-row", (rs) => rs.map((r) => r.id.slice("f-inputs.".length)));
check(`one row per input channel (${names.join(", ")})`, JSON.stringify(names) === JSON.stringify(eps.inputs.map((c) => c.name)));
for (const c of eps.inputs) {
  const label = await page.textContent(`${rowSel(c.name)} label`);
  check(`${c.name}'s label gives its unit and range (${label})`, label.includes(c.unit) && label.includes(String(c.min)) && label.includes(String(c.max)));
  check(`${c.name}'s hint is its doc`, (await hint(c.name)) === c.doc);
  check(`${c.name}'s interpolation starts at the row's ${c.interp}`, (await page.inputValue("#ii-" + c.name)) === c.interp);
}

// ---- a 1 Hz sine of 30° sampled at 50 Hz over 2 s, with a header and a comment ----
const FS = 50, DUR = 2, A = 30;
const T = [], V = [];
for (let k = 0; k <= FS * DUR; k++) { T.push(k / FS); V.push(A * Math.sin(2 * Math.PI * k / FS)); }
const vmin = Math.min(...V), vmax = Math.max(...V);
const sine = "# a 1 Hz handwheel sine, 50 Hz\ntime_s,sw_angle_deg\n" + T.map((t, k) => `${t},${V[k]}`).join("\n") + "\n";
await page.setInputFiles("#in-" + IN, csvFile("sine.csv", sine));
await page.waitForFunction((n) => document.getElementById("is-" + n).dataset.points, IN);
const summary = await page.textContent("#is-" + IN);
check(`the row summarises the table (${summary})`, summary.includes(`${T.length} points`) && summary.includes("t 0–2 s") && summary.includes(`${fmt(vmin)}…${fmt(vmax)}`));
check("the loaded table is drawn as a preview", (await page.locator("#input-preview .uplot").count()) === 1);
await setField(page, "o-duration_s", DUR);
await page.$$eval("#chans input", (cs, n) => cs.forEach((c) => { c.checked = c.value === n; }), IN);
check("the run finishes", (await runForm(page)) === "done");
const id = await page.getAttribute("#run-id", "data-id");
const stored = await api("/v1/runs/" + id);
const got = stored.result && stored.result.inputs && stored.result.inputs[IN];
check(`the daemon's result names the table (${JSON.stringify(got)})`,
  got && got.interp === "linear" && got.points === T.length && got.t_first_s === 0 && got.t_last_s === DUR);
// The frames the page received from the daemon: sw_angle_deg is the table linearly interpolated.
const fr = await page.evaluate((n) => { const r = runs[runs.length - 1]; const i = r.channels.findIndex((c) => c.name === n); return { t: r.t, y: r.ys[i] }; }, IN);
const lin = (t) => { const k = Math.min(T.length - 2, Math.floor(t * FS + 1e-9)); const s = (t - T[k]) / (T[k + 1] - T[k]); return V[k] + s * (V[k + 1] - V[k]); };
let worst = 0;
for (let i = 0; i < fr.t.length; i++) worst = Math.max(worst, Math.abs(fr.y[i] - lin(Math.min(fr.t[i], DUR))));
check(`${fr.t.length} sw_angle_deg frames follow the table (largest difference ${worst.toExponential(2)} deg)`,
  fr.t.length > T.length && worst <= 1e-9 * (row.max - row.min));
const amp = Math.max(...fr.y.map(Math.abs));
check(`the frames swing as the table does (peak ${amp.toFixed(4)} deg, the table's ${fmt(vmax)})`, near(amp, vmax, 1e-9));
const entry = await page.textContent("#history tbody tr:first-child td:nth-child(4)");
check(`the history entry names the inputs (${entry})`, entry.includes(`inputs: ${IN} (sine.csv, ${T.length} points, linear)`));
const legend = await page.locator("#plot .uplot").first().locator(".u-legend .u-series .u-label").allTextContents();
check(`the chart's label names the inputs (${legend.join(" | ")})`, legend.some((l) => l.includes("inputs: " + IN)));
check("the link says it cannot carry the table", await page.isVisible("#run-link-note"));
check("the link holds no table", !(await page.getAttribute("#run-link", "href")).includes("inputs"));
await shot(page, "inputs-eps-sine");

// ---- hold: the same table as a staircase ----
await page.selectOption("#ii-" + IN, "hold");
check("the hold run finishes", (await runForm(page)) === "done");
const held = (await api("/v1/runs/" + (await page.getAttribute("#run-id", "data-id")))).result.inputs[IN];
check(`the daemon ran the table held (${held.interp})`, held.interp === "hold");
const frh = await page.evaluate((n) => { const r = runs[runs.length - 1]; const i = r.channels.findIndex((c) => c.name === n); return { t: r.t, y: r.ys[i] }; }, IN);
let onStep = 0;
for (let i = 0; i < frh.t.length; i++) {
  const k = Math.min(T.length - 1, Math.floor(frh.t[i] * FS + 1e-9));
  // a frame at a breakpoint shows the segment it closes (docs/inputs.md): either neighbour
  if (Math.abs(frh.y[i] - V[k]) <= 1e-9 || (k > 0 && Math.abs(frh.t[i] - T[k]) < 1e-9 && Math.abs(frh.y[i] - V[k - 1]) <= 1e-9)) onStep++;
}
check(`held: every frame is a table value (${onStep} of ${frh.t.length})`, onStep === frh.t.length);
await page.selectOption("#ii-" + IN, "linear");

// ---- refused at the row, nothing sent ----
async function refused(what, text, want) {
  const before = posts;
  if (!(await page.isDisabled("#ic-" + IN))) await page.click("#ic-" + IN);
  await page.setInputFiles("#in-" + IN, csvFile("bad.csv", text));
  await page.waitForFunction((n) => document.getElementById("f-inputs." + n).classList.contains("bad"), IN);
  const h = await hint(IN);
  check(`${what}: refused at the row (${h})`, want.every((w) => h.includes(w)));
  const state = await runForm(page);
  check(`${what}: Run is refused (${state})`, state === "invalid" && (await isBad(IN)));
  check(`${what}: no request was sent`, posts === before);
}
await refused("a time that does not increase", "time_s,v\n0,0\n0.5,10\n# note\n0.5,20\n1,0\n", ["line 5", "0.5 s", "strictly increasing"]);
await refused("a value out of range", `0,0\n1,${row.max + 1}\n`, ["line 2", `${row.max + 1}`, "out of range", String(row.max)]);
await refused("a cell that is not a number", "0,0\n1,abc\n", ["line 2", "abc", "not a number"]);
await refused("three columns", "0,0\n1,1,1\n", ["line 2", "two columns"]);
await page.click("#ic-" + IN);
check("clear: the row is back to the built-in input", !(await isBad(IN)) && (await page.textContent("#is-" + IN)) === "built-in input");
const excl = eps.inputs.find((c) => c.name !== IN && c.exclusive && c.exclusive === row.exclusive);
if (excl) {
  const before = posts;
  await page.setInputFiles("#in-" + IN, csvFile("a.csv", "0,0\n1,10\n"));
  await page.setInputFiles("#in-" + excl.name, csvFile("b.csv", "0,0\n1,1\n"));
  await page.waitForFunction((n) => document.getElementById("is-" + n).dataset.points, excl.name);
  const state = await runForm(page);
  check(`${IN} and ${excl.name} exclude each other: refused at the row (${await hint(excl.name)})`,
    state === "invalid" && (await isBad(excl.name)) && (await hint(excl.name)).includes(IN) && posts === before);
  await page.click("#ic-" + IN); await page.click("#ic-" + excl.name);
}

// ---- ?check=0: the page sends the table, the daemon refuses it, the row shows why ----
await open(page, "?model=eps&check=0");
const badT = { t: [0, 0.5, 0.5, 1], v: [0, 10, 20, 0] };
await page.setInputFiles("#in-" + IN, csvFile("bad.csv", badT.t.map((t, k) => `${t},${badT.v[k]}`).join("\n")));
await page.waitForFunction((n) => document.getElementById("is-" + n).dataset.points, IN);
const srv = await fetch(URL_ + "/v1/runs", { method: "POST", headers: { "Content-Type": "application/json" },
  body: JSON.stringify({ model: "eps", inputs: { [IN]: { ...badT, interp: "linear" } }, output: { duration_s: 1 } }) });
const err = (await srv.json()).error;
check(`the daemon refuses it, naming inputs.${IN} (${srv.status} ${err.param})`, srv.status === 422 && err.param === "inputs." + IN);
const state = await runForm(page);
check(`with check=0 the page sent it and shows the daemon's refusal at the row (${state}: ${await hint(IN)})`,
  (await page.getAttribute("#state", "data-state")) === "error" && (await isBad(IN)) && (await hint(IN)) === err.message);
// Chromium logs every refused request as a console error: this one was expected (one 422).
const logged = b.errors.findIndex((e) => e.includes("status of 422"));
check("the refusal is the only request that failed", logged >= 0 && b.errors.filter((e) => e.includes("status of")).length === 1);
if (logged >= 0) b.errors.splice(logged, 1);
await page.click("#ic-" + IN);

// ---- the history keeps the small table across a reload; "to form" puts it back ----
await open(page, "?model=eps");
const first = await page.evaluate(() => runs.find((r) => r.inputs).n);
const label = await page.textContent(`#run-${first} td:nth-child(4)`);
check(`after a reload the entry still names the inputs (${label})`, label.includes(`inputs: ${IN} (sine.csv`));
await page.click(`#run-${first} button:has-text("to form")`);
check(`to form: the table is back in its row (${await page.textContent("#is-" + IN)})`,
  (await page.getAttribute("#is-" + IN, "data-points")) === String(T.length));

// ---- stability has its own rows ----
const stab = models.find((m) => m.name === "stability");
if (stab) {
  await page.click("#model-stability");
  const sn = await page.$$eval("#input-rows .input-row", (rs) => rs.map((r) => r.id.slice("f-inputs.".length)));
  check(`stability: its rows (${sn.join(", ")})`, (await page.isVisible("#inputs")) && JSON.stringify(sn) === JSON.stringify(stab.inputs.map((c) => c.name)));
}

// ---- a model without inputs hides the fieldset; back to eps starts with no table ----
await page.click("#model-" + without.name);
check(`${without.name} has no input channels: the fieldset is hidden`, !(await page.isVisible("#inputs")));
await page.click("#model-eps");
check("back on eps the fieldset shows, its rows empty", (await page.isVisible("#inputs")) && (await page.textContent("#is-" + IN)) === "built-in input");
await finish(b);
